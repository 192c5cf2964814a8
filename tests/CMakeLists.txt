# Test suites, one folder per library; each links only its own library.
# Tests labelled "vcan" need a real kernel CAN interface (vcan0): ./hil test
# runs them through vcan_setup/with-vcan.
add_library(hilbench_test_support INTERFACE)
target_include_directories(hilbench_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support/include)

add_subdirectory(common)
add_subdirectory(can_protocol)
add_subdirectory(plant_model)
add_subdirectory(controller_under_test)
add_subdirectory(bench)
add_subdirectory(sweep)
if(HILBENCH_FUZZ)
  add_subdirectory(fuzz)
endif()

# vcan_setup's failure paths: clear errors, no hangs.
add_test(NAME vcan_setup_error_paths COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vcan_setup/with_vcan_errors_test.sh)
set_tests_properties(vcan_setup_error_paths PROPERTIES LABELS setup TIMEOUT 300)
# with-vcan --boards' host side (vcan_setup/board-host): its refusals, a real
# board started on a slot's socket and stopped, its end with its parent.
if(HILBENCH_FIRMWARE)
  add_test(NAME vcan_setup_board_host COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vcan_setup/board_host_test.sh
    ${HILBENCH_FIRMWARE_ELF} $<TARGET_FILE:hilbench_controller_node>
    ${PROJECT_SOURCE_DIR}/controller_under_test/gains/paper_smc_dob_pid.yaml)
  set_tests_properties(vcan_setup_board_host PROPERTIES LABELS setup TIMEOUT 120)
endif()

# The fuzzing campaign's verdicts (tests/fuzz/run-fuzzers.sh), with stand-in
# harnesses: a slow unit or timeout that does not happen again alone is not
# a finding; a reproduced one and a crash are. Label setup: a script, nothing
# for the sanitizers to instrument.
add_test(NAME fuzz_campaign_verdicts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzers_verdict_test.sh)
set_tests_properties(fuzz_campaign_verdicts PROPERTIES LABELS setup TIMEOUT 60)

# netem acts on vcan0 only when vcan was loaded with echo=1 (vcan_setup does).
add_test(NAME vcan_netem_echo COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vcan_setup/netem_vcan_test.sh $<TARGET_FILE:hilbench>)
set_tests_properties(vcan_netem_echo PROPERTIES LABELS vcan TIMEOUT 120 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

set_tests_properties(vcan_netem_echo PROPERTIES RESOURCE_LOCK vcan0)

# Structure: function length and include cycles in bench/src and can_protocol/src.
add_test(NAME style_function_length COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/style/style_test.sh)
