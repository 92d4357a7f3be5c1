find_package(nlohmann_json 3 REQUIRED)
add_library(roughgas_compare measured_data.cpp fit.cpp comparison.cpp report.cpp synthetic.cpp models.cpp
                             observables.cpp steady_state.cpp intervals.cpp)
target_link_libraries(roughgas_compare PUBLIC roughgas_edmd roughgas_dem roughgas_lammps roughgas_kinetic_theory roughgas_sensors GSL::gsl
                                        nlohmann_json::nlohmann_json)
target_compile_definitions(roughgas_compare PRIVATE ROUGHGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

