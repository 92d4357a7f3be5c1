add_executable(roughgas main.cpp)
target_link_libraries(roughgas PRIVATE roughgas_fit roughgas_sensors CLI11::CLI11)
target_compile_definitions(roughgas PRIVATE ROUGHGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            ROUGHGAS_PYTHON="${ROUGHGAS_PYTHON}")
# The README promises the binary at build/roughgas.
set_target_properties(roughgas PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS roughgas RUNTIME DESTINATION bin)
