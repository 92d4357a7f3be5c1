# The effect library: every file of core/effects/, registered in core/effects/registry.hpp.
file(GLOB effect_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/effects/*.cpp)
add_library(roughgas_core
  scenario.cpp
  initial_state.cpp
  observables.cpp
  h5md.cpp
  progress.cpp
  effects.cpp
  model.cpp
  viscoelastic.cpp
  soft_tangential.cpp
  ${effect_sources}
)
target_include_directories(roughgas_core PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(roughgas_core PUBLIC ${HDF5_DEFINITIONS} ROUGHGAS_VERSION="${PROJECT_VERSION}")
target_link_libraries(roughgas_core PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt GSL::gsl ${HDF5_LIBRARIES})
