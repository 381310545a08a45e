# Shared warning flags for every neumann target.
add_library(neumann_warnings INTERFACE)
target_compile_options(neumann_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers
  # GCC 12 reports false -Wrestrict overlaps inside std::string concatenation (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
