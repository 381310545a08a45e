# One library per layer (docs/ARCHITECTURE.md); dependencies point down the layers.
#   neu_core (core, math, geometry) <- neu_accel, neu_materials, neu_samplers, neu_io, neu_lights,
#   neu_range_search
#   neu_scene (scene, camera: what is rendered) <- accel, materials, lights
#   neu_scene_file (the JSON, pbrt-v4 and Mitsuba 3 scene formats: scene + render settings) <- neu_scene, io, samplers, film
#   neu_integrators <- neu_scene_file, neu_range_search; the neumann app <- neu_integrators
function(neu_layer name)
  cmake_parse_arguments(L "" "" "DIRS;DEPS;PRIVATE_DEPS" ${ARGN})
  set(srcs)
  foreach(d ${L_DIRS})
    file(GLOB s CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/*.cpp)
    list(APPEND srcs ${s})
  endforeach()
  if(NOT NEU_ENABLE_EMBREE)
    list(FILTER srcs EXCLUDE REGEX "embree_adapter\\.cpp$")
  endif()
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${L_DEPS} PRIVATE neumann_warnings ${L_PRIVATE_DEPS})
    if(NEU_PYTHON_MODULE)  # linked into the shared Python module too (cmake/python.cmake)
      set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    endif()
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${L_DEPS})
  endif()
endfunction()

neu_layer(neu_core DIRS core math geometry DEPS Threads::Threads TBB::tbb fmt::fmt)
set(NEU_ACCEL_PRIVATE)
if(NEU_ENABLE_EMBREE)
  set(NEU_ACCEL_PRIVATE embree)
endif()
neu_layer(neu_accel DIRS accel DEPS neu_core PRIVATE_DEPS ${NEU_ACCEL_PRIVATE})
if(NEU_ENABLE_EMBREE)
  target_compile_definitions(neu_accel PUBLIC NEU_HAVE_EMBREE=1)
endif()
neu_layer(neu_io DIRS scene/loaders film/io DEPS neu_core PRIVATE_DEPS OpenEXR::OpenEXR)
if(TARGET neu_io)
  get_target_property(_t neu_io TYPE)
  if(_t STREQUAL "STATIC_LIBRARY")
    target_include_directories(neu_io SYSTEM PRIVATE /usr/include/stb)
  endif()
endif()
neu_layer(neu_materials DIRS materials DEPS neu_core)
neu_layer(neu_samplers DIRS samplers DEPS neu_core)
neu_layer(neu_lights DIRS lights DEPS neu_core)
neu_layer(neu_range_search DIRS range_search DEPS neu_core)
neu_layer(neu_film DIRS film DEPS neu_core neu_io)
neu_layer(neu_scene DIRS scene DEPS neu_accel neu_materials neu_lights)
neu_layer(neu_scene_file DIRS scene_file scene_file/pbrt scene_file/mitsuba scene_file/gltf DEPS neu_scene neu_io neu_samplers neu_film
          PRIVATE_DEPS pugixml::pugixml TinyGLTF::TinyGLTF)
# tiny_gltf.h includes <stb_image.h>, which Debian's libstb-dev puts in /usr/include/stb.
target_include_directories(neu_scene_file SYSTEM PRIVATE /usr/include/stb)
neu_layer(neu_integrators DIRS integrators integrators/photon integrators/vcm integrators/many_lights integrators/mlt DEPS neu_scene_file neu_range_search)

# Per-ISA translation units (picked at run time); everything else targets baseline x86-64.
file(GLOB NEU_AVX2_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_avx2.cpp)
set_source_files_properties(${NEU_AVX2_SOURCES} PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-mbmi;-mlzcnt;-mf16c")
file(GLOB NEU_AVX512_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_avx512.cpp)
set_source_files_properties(${NEU_AVX512_SOURCES} PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx512dq;-mavx512bw;-mavx2;-mfma;-mbmi;-mlzcnt")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp)
  file(GLOB NEU_APP_SOURCES CONFIGURE_DEPENDS app/*.cpp)
  add_executable(neumann ${NEU_APP_SOURCES})
  target_link_libraries(neumann PRIVATE neu_integrators neumann_warnings CLI11::CLI11)
  set_target_properties(neumann PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  # `cmake --install build` puts the renderer on the PATH (default prefix /usr/local).
  include(GNUInstallDirs)
  install(TARGETS neumann RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

