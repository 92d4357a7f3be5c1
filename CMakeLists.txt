cmake_minimum_required(VERSION 3.20)
project(roughgas VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# No -ffast-math: results must be reproducible bit for bit and NaN checks must work.
add_compile_options(-Wall -Wextra -Wpedantic)

# AddressSanitizer and UndefinedBehaviorSanitizer over all the code (scripts/sanitize-and-fuzz):
# undefined behaviour fails the test at once instead of printing and going on.
option(ROUGHGAS_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# The libFuzzer targets of tests/fuzz (clang): every library instrumented for coverage, the
# fuzzer's main linked into the fuzz executables only.
option(ROUGHGAS_FUZZ "Build the libFuzzer targets (clang, with ROUGHGAS_SANITIZE and ROUGHGAS_TESTS)" OFF)
if(ROUGHGAS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    # Reports with file and line; Eigen's internals left to AddressSanitizer alone
    # (tests/sanitizer-ignorelist.txt: their undefined-behaviour checks keep them from being inlined).
    add_compile_options(-gline-tables-only -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/tests/sanitizer-ignorelist.txt)
  endif()
endif()
if(ROUGHGAS_FUZZ)
  if(NOT ROUGHGAS_SANITIZE OR NOT ROUGHGAS_TESTS OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ROUGHGAS_FUZZ needs clang, ROUGHGAS_SANITIZE=ON and ROUGHGAS_TESTS=ON "
                        "(e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(Boost REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS CXX)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
# MPI spreads ensembles over ranks (core/ensemble.hpp); without it the runner uses this process's threads.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only
find_package(MPI COMPONENTS CXX)
option(ROUGHGAS_MPI "Spread ensembles over MPI ranks under mpirun (needs OpenMPI: libopenmpi-dev)" ${MPI_CXX_FOUND})

set(ROUGHGAS_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with Debian's numpy/h5py/matplotlib")

# The Python module (python/) where pybind11 is found, for the Python of ROUGHGAS_PYTHON.
set(Python_EXECUTABLE ${ROUGHGAS_PYTHON})
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
option(ROUGHGAS_PYTHON_MODULE "Build the Python module roughgas" ${pybind11_FOUND})
if(ROUGHGAS_PYTHON_MODULE AND NOT pybind11_FOUND)
  message(FATAL_ERROR "ROUGHGAS_PYTHON_MODULE=ON needs pybind11 for ${ROUGHGAS_PYTHON}: apt-get install pybind11-dev "
                      "python3-dev python3-numpy (scripts/install-deps), or -DROUGHGAS_PYTHON_MODULE=OFF")
endif()
if(ROUGHGAS_PYTHON_MODULE)
  # The module is a shared object that links the static libraries.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(core)
add_subdirectory(kinetic_theory)
add_subdirectory(edmd)
add_subdirectory(dem)
add_subdirectory(lammps)
add_subdirectory(sensors)
add_subdirectory(compare)
add_subdirectory(fit)
add_subdirectory(cli)
if(ROUGHGAS_PYTHON_MODULE)
  add_subdirectory(python)
endif()

option(ROUGHGAS_TESTS "Build the test suite" ON)
option(ROUGHGAS_BENCH "Build the benchmarks" ON)
if(ROUGHGAS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROUGHGAS_BENCH)
  add_subdirectory(bench)
endif()
