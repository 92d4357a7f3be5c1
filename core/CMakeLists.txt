add_library(roughgas_core
  scenario.cpp
  initial_state.cpp
  observables.cpp
  h5md.cpp
  progress.cpp
  effects.cpp
  viscoelastic.cpp
  soft_tangential.cpp
  effects/air_drag_linear.cpp
  effects/air_drag_quadratic.cpp
  effects/rolling_resistance.cpp
  effects/torsional_friction.cpp
  effects/residual_acceleration.cpp
  effects/velocity_dependent_restitution.cpp
  effects/wall_dissipation.cpp
  effects/clustering.cpp
)
target_include_directories(roughgas_core PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(roughgas_core PUBLIC ${HDF5_DEFINITIONS} ROUGHGAS_VERSION="${PROJECT_VERSION}")
target_link_libraries(roughgas_core PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt GSL::gsl ${HDF5_LIBRARIES})
