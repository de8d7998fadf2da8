# cfgail: goal-conditioned imitation learning with counterfactual data from a structural causal model.
cmake_minimum_required(VERSION 3.22)
project(cfgail VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# ON for `pip install .` (pyproject.toml): the libraries and the Python module only, no CLI,
# benchmarks or tests
option(CFGAIL_PYTHON_ONLY "Build only the Python module and the libraries it links" OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# keep LibTorch's >1 GB translation units from running more than two at a time
set_property(GLOBAL APPEND PROPERTY JOB_POOLS heavy=2)

# dependencies, all from Debian packages (scripts/setup.sh installs them)
find_package(mujoco REQUIRED)
find_package(Torch REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json REQUIRED)
if(NOT CFGAIL_PYTHON_ONLY)
  find_package(CLI11 REQUIRED)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
endif()
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(MPI REQUIRED COMPONENTS C)  # data-parallel training (mpirun -np N cfgail train)
set(CFGAIL_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with Debian's h5py and matplotlib")

include(cmake/cfgail_helpers.cmake)
if(NOT CFGAIL_PYTHON_ONLY)
  include(CTest)
endif()

# modules, in dependency order: core <- env <- expert; core <- data; core <- nn <- rl <- {gail, scm} <- train;
# env <- viz
add_subdirectory(src/cfgail/core)
add_subdirectory(src/cfgail/env)
add_subdirectory(src/cfgail/viz)
add_subdirectory(src/cfgail/expert)
add_subdirectory(src/cfgail/data)
add_subdirectory(src/cfgail/nn)
add_subdirectory(src/cfgail/rl)
add_subdirectory(src/cfgail/gail)
add_subdirectory(src/cfgail/scm)
add_subdirectory(src/cfgail/train)
add_subdirectory(python)
if(CFGAIL_PYTHON_ONLY)
  return()
endif()
add_subdirectory(apps/cfgail)
add_subdirectory(bench)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
