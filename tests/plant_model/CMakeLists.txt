hilbench_gtest(plant_model_tests SOURCES
  dynamics_test.cpp integration_test.cpp vehicle_file_test.cpp disturbances_test.cpp sensor_motor_test.cpp
  fixed_nvector_test.cpp airframe_plant_test.cpp
  LIBS hilbench::plant_model SUNDIALS::nvecserial_shared)
