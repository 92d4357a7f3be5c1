add_library(roughgas_edmd engine.cpp free_flight.cpp)
target_link_libraries(roughgas_edmd PUBLIC roughgas_core)
