add_executable(roughgas main.cpp)
target_link_libraries(roughgas PRIVATE roughgas_edmd roughgas_dem roughgas_kinetic_theory CLI11::CLI11)
# The README promises the binary at build/roughgas.
set_target_properties(roughgas PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
