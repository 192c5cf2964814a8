hilbench_gtest(controller_core_tests SOURCES scalar_test.cpp core_test.cpp allocation_test.cpp attitude_estimator_test.cpp LIBS hilbench::controller_under_test)
# The closed loop needs the plant as well: its own binary, so the core's unit
# tests still link only the core.
hilbench_gtest(controller_closed_loop_tests SOURCES closed_loop_test.cpp
  LIBS hilbench::controller_under_test hilbench::plant_model)
hilbench_gtest(controller_binding_tests SOURCES binding_test.cpp dronecan_binding_test.cpp LIBS hilbench::controller_binding)
hilbench_gtest(controller_node_tests SOURCES node_test.cpp LIBS hilbench::controller_node hilbench::can_transport)
hilbench_gtest(controller_node_vcan_tests SOURCES node_vcan_test.cpp
  LIBS hilbench::controller_node hilbench::can_transport hilbench_test_support LABELS vcan)
target_compile_definitions(controller_node_vcan_tests PRIVATE HILBENCH_NODE_EXE="$<TARGET_FILE:hilbench_controller_node>")
add_dependencies(controller_node_vcan_tests hilbench_controller_node)

# Label "threads": exercised threads (virtual bus, node thread); ./hil test
# runs these under ThreadSanitizer (preset tsan).
set_property(TEST controller_node_tests APPEND PROPERTY LABELS threads)
set_tests_properties(controller_node_vcan_tests PROPERTIES RESOURCE_LOCK vcan0)
