hilbench_gtest(can_protocol_tests SOURCES crc8_test.cpp codec_test.cpp e2e_test.cpp dbc_consistency_test.cpp slcan_test.cpp
  container_test.cpp dronecan_test.cpp
  LIBS hilbench::can_protocol nlohmann_json::nlohmann_json)
# DroneCAN transfers encoded by pydronecan (an independent implementation).
target_compile_definitions(can_protocol_tests PRIVATE
  HILBENCH_DRONECAN_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/data/dronecan_golden.json")
hilbench_gtest(can_transport_vcan_tests SOURCES socketcan_vcan_test.cpp
  LIBS hilbench::can_transport hilbench_test_support LABELS vcan)
target_compile_definitions(can_transport_vcan_tests PRIVATE
  HILBENCH_PYTHON_CAN_CHECK="${CMAKE_CURRENT_SOURCE_DIR}/python_can_reads_log.py")
hilbench_gtest(can_transport_tests SOURCES transport_test.cpp LIBS hilbench::can_transport)

# Cross-check against an independent DBC implementation (npm: candied).
add_executable(can_codec_vectors codec_vectors.cpp)
target_link_libraries(can_codec_vectors PRIVATE hilbench::can_protocol hilbench_warnings)
add_test(NAME can_protocol_dbc_npm_crosscheck
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/npm_crosscheck/run.sh $<TARGET_FILE:can_codec_vectors>
          ${PROJECT_SOURCE_DIR}/can_protocol/hilbench.dbc ${CMAKE_CURRENT_BINARY_DIR}/npm_crosscheck)
set_tests_properties(can_protocol_dbc_npm_crosscheck PROPERTIES LABELS npm TIMEOUT 300)
# The CAN FD containers (both pages of CTRL_FD_ANSWER) against
# hilbench_fd.dbc as Debian's canmatrix decodes it.
add_test(NAME can_protocol_fd_dbc_canmatrix_crosscheck
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/canmatrix_crosscheck/run.sh $<TARGET_FILE:can_codec_vectors>
          ${PROJECT_SOURCE_DIR}/can_protocol/hilbench_fd.dbc ${CMAKE_CURRENT_BINARY_DIR}/canmatrix_crosscheck)
set_tests_properties(can_protocol_fd_dbc_canmatrix_crosscheck PROPERTIES TIMEOUT 120)

add_test(NAME can_protocol_doc_table COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/doc_table_test.sh
  $<TARGET_FILE:hilbench_protocol_table> ${PROJECT_SOURCE_DIR}/docs/protocol.md)

# Label "threads": exercised threads (virtual bus, node thread); ./hil test
# runs these under ThreadSanitizer (preset tsan).
set_property(TEST can_transport_tests APPEND PROPERTY LABELS threads)
set_tests_properties(can_transport_vcan_tests PROPERTIES RESOURCE_LOCK vcan0)

# Real CAN controller drivers: the emulated SJA1000s can0/can1 (vcan label).
hilbench_gtest(can_transport_sja1000_tests SOURCES sja1000_adapter_test.cpp
  LIBS hilbench::can_transport hilbench_test_support LABELS vcan)
set_tests_properties(can_transport_sja1000_tests PROPERTIES RESOURCE_LOCK "can0;can1")

# hilbench_fd.dbc is generated from hilbench.dbc: it must be what the
# generator makes of the DBC as it is now.
add_test(NAME can_protocol_fd_dbc_generated
  COMMAND bash -c "/usr/bin/python3 \"$0/tools/make_fd_dbc.py\" \"$0/hilbench.dbc\" | diff - \"$0/hilbench_fd.dbc\""
          ${PROJECT_SOURCE_DIR}/can_protocol)
