add_library(roughgas_fit
  parameters.cpp observed.cpp noise.cpp correction.cpp least_squares.cpp residual_tests.cpp candidates.cpp
  space_mapping.cpp gauss_newton.cpp closure_bias.cpp diagnosis.cpp report.cpp)
target_link_libraries(roughgas_fit PUBLIC roughgas_compare)
target_compile_definitions(roughgas_fit PRIVATE ROUGHGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
