# The neumann Python module (python/): built when the Python headers and pybind11 are found.
# Sets NEU_PYTHON_MODULE (ON when it is built; src/CMakeLists.txt then compiles the static layers
# with -fPIC, which a shared module linking them needs) and NEU_PYTHON_WHY (why not, otherwise).
set(NEU_PYTHON_MODULE OFF)
if(NOT NEU_BUILD_PYTHON)
  set(NEU_PYTHON_WHY "NEU_BUILD_PYTHON is OFF")
  return()
endif()
if(NEU_SANITIZE OR NEUMANN_FUZZ)
  # An ASan-instrumented module cannot load into an uninstrumented interpreter.
  set(NEU_PYTHON_WHY "not built with the sanitizers (ASan cannot load into an uninstrumented python3)")
  message(STATUS "neumann Python module: ${NEU_PYTHON_WHY}")
  return()
endif()
# The interpreter the module is built for is the one its tests run with: Debian's, which has
# python3-numpy and python3-pytest, unless -DPython3_EXECUTABLE=... names another (a pyenv
# python3 first on the PATH may lack numpy).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND)
  set(NEU_PYTHON_WHY "the Python headers were not found (Debian: apt-get install python3-dev)")
elseif(NOT pybind11_FOUND)
  set(NEU_PYTHON_WHY "pybind11 was not found (Debian: apt-get install pybind11-dev)")
else()
  set(NEU_PYTHON_MODULE ON)
  message(STATUS "neumann Python module: for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")
  return()
endif()
message(STATUS "neumann Python module: not built, ${NEU_PYTHON_WHY}")
