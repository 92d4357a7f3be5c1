add_library(roughgas_lammps deck.cpp import.cpp run.cpp)
target_link_libraries(roughgas_lammps PUBLIC roughgas_dem)
