# plant_model: the nonlinear multirotor attitude plant (pure library: no CAN,
# no I/O beyond loading its parameter file).
hilbench_library(plant_model SOURCES
  src/version.cpp src/multirotor.cpp src/plant.cpp src/fixed_nvector.cpp
  src/vehicle.cpp src/disturbances.cpp src/sensors.cpp src/sensor_path.cpp)
hilbench_fuzz_coverage(src/vehicle.cpp)
target_link_libraries(hilbench_plant_model PUBLIC Eigen3::Eigen hilbench::config hilbench::common
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunnonlinsolfixedpoint_shared)
target_compile_definitions(hilbench_plant_model PUBLIC
  HILBENCH_VEHICLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/vehicles")
