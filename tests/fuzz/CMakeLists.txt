# The libFuzzer targets (docs/dev/reliability.md, "Fuzzing and sanitizers"): each feeds one
# reader with bytes, its seed corpus in tests/fuzz/corpus/<target>/; scripts/sanitize-and-fuzz
# runs each for a bounded time.
foreach(target fuzz_scenario fuzz_measured_data fuzz_checkpoint)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE roughgas_fit roughgas_h5_recipe)
  target_compile_definitions(${target} PRIVATE ROUGHGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
