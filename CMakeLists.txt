cmake_minimum_required(VERSION 3.25)
project(hilbench VERSION 0.1.0 DESCRIPTION "Hardware-in-the-loop test bench for multirotor attitude controllers over CAN" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(HILBENCH_WERROR "Treat warnings as errors" OFF)
option(HILBENCH_BUILD_TESTS "Build the googletest suites" ON)
option(HILBENCH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# OFF: the googletest binaries labelled vcan are left out of the default
# build target (their ctest entries stay, labelled vcan). ./hil test builds
# its sanitizer trees so: they run only the tests that are not vcan.
option(HILBENCH_BUILD_VCAN_TESTS "Build the googletest binaries of the vcan tests by default" ON)
set(HILBENCH_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list, e.g. address,undefined")
option(HILBENCH_FUZZ "Build the libFuzzer harnesses (clang only; coverage feedback in the sources they fuzz: hilbench_fuzz_coverage)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HilbenchTargets)

# Dependencies: Debian packages only, found through their CMake configs.
find_package(SUNDIALS 6.4 REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp 0.7 REQUIRED CONFIG)
find_package(CLI11 2.1 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(Threads REQUIRED)
if(HILBENCH_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED CONFIG)
endif()
if(HILBENCH_BUILD_BENCHMARKS)
  find_package(benchmark 1.7 REQUIRED CONFIG)
endif()

add_subdirectory(common)
add_subdirectory(can_protocol)
add_subdirectory(plant_model)
add_subdirectory(controller_under_test)
add_subdirectory(bench)

if(HILBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
