# Shared warning flags for every neumann target.
add_library(neumann_warnings INTERFACE)
target_compile_options(neumann_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)
