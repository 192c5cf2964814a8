hilbench_gtest(bench_smoke_vcan_tests SOURCES smoke_vcan_test.cpp
  LIBS hilbench::bench hilbench_test_support LABELS vcan)
target_compile_definitions(bench_smoke_vcan_tests PRIVATE HILBENCH_EXE="$<TARGET_FILE:hilbench>")
add_dependencies(bench_smoke_vcan_tests hilbench)
hilbench_gtest(bench_smoke_payload_tests SOURCES smoke_payload_test.cpp LIBS hilbench::bench)

# hilbench tune reproduces the paper's worked check: Kp 0.9675, d 0.108 s,
# beta 4 -> Kc 3.61 (Table 2); tauI and tauD by the same eq. (23).
add_test(NAME bench_tune_worked_check COMMAND hilbench tune --kp 0.9675 --delay 0.108 --beta 4)
set_tests_properties(bench_tune_worked_check PROPERTIES
  PASS_REGULAR_EXPRESSION "\"Kc\":3\\.60[0-9]*,\"crossover_radps\":3\\.57[0-9]*,\"phase_margin_deg\":55\\.6[0-9]*,\"tauD_s\":0\\.0185[0-9]*,\"tauI_s\":0\\.991[0-9]*")
# Table 2's printed outer PID on the paper's model: 14.35 deg of phase margin
# (docs/paper_reproduction.md; the core test has the independent reference).
add_test(NAME bench_tune_given_gains COMMAND hilbench tune --kp 0.9675 --delay 0.108 --kc 3.61 --taui 0.2 --taud 0.0019)
set_tests_properties(bench_tune_given_gains PROPERTIES
  PASS_REGULAR_EXPRESSION "\"given\":{\"Kc\":3\\.61,\"crossover_radps\":4\\.94[0-9]*,\"phase_margin_deg\":14\\.35[0-9]*")
add_test(NAME bench_tune_rejects_partial_gains COMMAND hilbench tune --kp 0.9675 --delay 0.108 --kc 3.61)
set_tests_properties(bench_tune_rejects_partial_gains PROPERTIES WILL_FAIL TRUE)
add_test(NAME bench_tune_rejects_bad_input COMMAND hilbench tune --kp -1 --delay 0.1)
set_tests_properties(bench_tune_rejects_bad_input PROPERTIES WILL_FAIL TRUE)

# Scenario acceptance: every shipped scenario's verdict matches its 'expect:',
# nothing is lost, bad files are refused, reruns are identical, and a killed
# controller is detected. In process (virtual bus) and over vcan0.
set(ACCEPT ${CMAKE_CURRENT_SOURCE_DIR}/acceptance.sh)
set(SC ${PROJECT_SOURCE_DIR}/scenarios)
# Over CAN the suite is split in two halves, one on vcan0 and one on vcan1,
# so that ctest -j2 in the VM runs them side by side. Every vcan test holds a
# RESOURCE_LOCK on the interfaces it uses (two runs on one interface would
# see each other's frames); realtime tests lock both, to run alone.
set(ACCEPT_SCENARIOS_A ${SC}/paper/table1_proposed.yaml ${SC}/paper/attitude_steps.yaml
  ${SC}/checks/every_check_type.yaml ${SC}/faults/drop_10pct.yaml ${SC}/faults/corrupt_bits.yaml
  ${SC}/faults/duplicate.yaml ${SC}/faults/foreign_flood.yaml ${SC}/faults/controller_silence.yaml
  ${SC}/faults/delay_1ms.yaml ${SC}/faults/delay_4ms.yaml ${SC}/faults/drop_1pct.yaml)
set(ACCEPT_SCENARIOS_B ${SC}/paper/table1_pid.yaml ${SC}/paper/relay_autotune.yaml ${SC}/paper/rate_steps.yaml
  ${SC}/faults/reorder.yaml ${SC}/faults/drop_burst_50.yaml
  ${SC}/gusts/one_cosine_roll.yaml ${SC}/gusts/step_gust_pitch.yaml ${SC}/gusts/sine_yaw.yaml
  ${SC}/gusts/dryden_strong.yaml ${SC}/gusts/dryden_strong_pid.yaml
  ${SC}/faults/sensor_nan.yaml ${SC}/faults/sensor_frozen.yaml
  ${SC}/faults/corrupt_multibit.yaml ${SC}/faults/foreign_flood_full_rate.yaml)
file(GLOB BAD_SCENARIOS ${SC}/bad/*.yaml)
# The paper's Table 1 ordering (proposed below PID), on the vehicle before
# calibration and on the calibrated one.
add_test(NAME bench_table1_ordering_virtual COMMAND bash ${ACCEPT} order $<TARGET_FILE:hilbench>
  ${SC}/paper/table1_proposed.yaml ${SC}/paper/table1_pid.yaml)
add_test(NAME bench_table1_ordering_calibrated_virtual COMMAND bash ${ACCEPT} order $<TARGET_FILE:hilbench>
  ${SC}/paper/calibrated/table1_proposed.yaml ${SC}/paper/calibrated/table1_pid.yaml)
add_test(NAME bench_calibrate_virtual COMMAND bash ${ACCEPT} calibrate $<TARGET_FILE:hilbench>
  ${SC}/paper/relay_autotune.yaml ${PROJECT_SOURCE_DIR}/plant_model/vehicles/f550_sensor_path.yaml
  ${SC}/paper/calibrated/table1_pid.yaml)
set_tests_properties(bench_calibrate_virtual PROPERTIES TIMEOUT 300)
# In process only: the interface adds nothing to what these assert (the
# calibrated relay test's fit to the paper's Kp and d).
# The DroneCAN Table 1 runs (30 s lockstep, 7 s realtime) and the command
# timeout are flown by bench_dronecan_virtual, which checks more of them.
# The airframe scenarios in process: Table 1's 30 s profile on each airframe
# (bench_airframes_vcan0 flies its 7 s version over vcan0), the relay test
# on each airframe, the rotor failures (the octocopter and the X8 survive
# theirs, the quad does not), the firmware's octocopter run, its CAN FD twin
# (two container pages) and the DroneCAN runs on 8 and 4 ESCs; the plots of
# 4 and 8 rotors are checked on these.
set(AIRFRAME_SCENARIOS_VIRTUAL ${SC}/airframes/table1_iris.yaml ${SC}/airframes/table1_octo_x.yaml
  ${SC}/airframes/table1_x8.yaml
  ${SC}/airframes/relay_autotune_iris.yaml ${SC}/airframes/relay_autotune_octo_x.yaml
  ${SC}/airframes/relay_autotune_x8.yaml ${SC}/airframes/rotor_failure_x8.yaml ${SC}/airframes/rotor_failure_octo_x.yaml
  ${SC}/airframes/rotor_failure_iris.yaml ${SC}/airframes/table1_short_octo_x.yaml
  ${SC}/airframes/table1_short_octo_x_fd.yaml
  ${SC}/airframes/dronecan_table1_short_octo_x.yaml ${SC}/airframes/dronecan_table1_short_iris.yaml)
set(ACCEPT_SCENARIOS_VIRTUAL ${SC}/paper/relay_autotune_calibrated.yaml ${SC}/dronecan/table1_short.yaml
  ${SC}/dronecan/faults.yaml ${AIRFRAME_SCENARIOS_VIRTUAL})
add_test(NAME bench_scenarios_virtual COMMAND bash ${ACCEPT} scenarios $<TARGET_FILE:hilbench> virtual
  ${ACCEPT_SCENARIOS_A} ${ACCEPT_SCENARIOS_B} ${ACCEPT_SCENARIOS_VIRTUAL})
# Label repeats (natively only, see bench_statistical_virtual): under ASan
# bench_summary_schema flies every shipped scenario, these among them.
set_tests_properties(bench_scenarios_virtual PROPERTIES LABELS repeats)
add_test(NAME bench_statistical_virtual COMMAND bash ${ACCEPT} statistical $<TARGET_FILE:hilbench> virtual
  ${SC}/paper/table1_proposed_statistical.yaml ${SC}/statistics/statistical_near_limit.yaml
  ${SC}/statistics/statistical_noise_below_resolution.yaml)
# Label repeats: flights that another ASan test flies too. ./hil test runs
# these natively only. Here, hundreds of flights of the same statistical
# code: under ASan, bench_summary_schema flies every statistical scenario
# (five runs each) through the same campaign code.
set_tests_properties(bench_statistical_virtual PROPERTIES LABELS repeats)
add_test(NAME bench_bad_scenarios COMMAND bash ${ACCEPT} bad $<TARGET_FILE:hilbench> ${BAD_SCENARIOS})
add_test(NAME bench_rerun_identical_virtual COMMAND bash ${ACCEPT} rerun $<TARGET_FILE:hilbench> virtual ${SC}/paper/attitude_steps.yaml)
# Over CAN (CI time), the scenarios where the kernel path adds to
# what bench_scenarios_virtual asserts for every scenario: each message kind
# (DOB; AUTOTUNE in mode relay_autotune; RATE_SETPOINT in mode rate),
# corruption and duplicates through a real socket to a separate node
# process, the kernel filters under a full-rate foreign flood, silence and
# delay timing across processes. The others (gusts, sensor faults, loss and
# reordering patterns) act in the plant or in the bench's fault injector,
# above the transport, identically on every interface: with their seeded
# generators their injected counts are the same in process as over vcan.
# Table 1 flies its 7 s version (the same checks; the 30 s run is in
# bench_scenarios_virtual, and ./hil demo flies it over vcan0).
set(ACCEPT_SCENARIOS_VCAN0 ${SC}/paper/table1_proposed_short.yaml ${SC}/faults/corrupt_bits.yaml
  ${SC}/faults/controller_silence.yaml ${SC}/faults/delay_4ms.yaml)
set(ACCEPT_SCENARIOS_VCAN1 ${SC}/paper/relay_autotune.yaml ${SC}/paper/rate_steps.yaml
  ${SC}/faults/foreign_flood_full_rate.yaml ${SC}/faults/duplicate.yaml ${SC}/dronecan/faults.yaml)
add_test(NAME bench_scenarios_vcan0 COMMAND bash ${ACCEPT} scenarios $<TARGET_FILE:hilbench> vcan0 ${ACCEPT_SCENARIOS_VCAN0})
# Every shipped airframe flies Table 1's 7 s version over vcan0 with the
# node as its own process (4, 8 and 8 coaxial rotors: CTRL_MOTORS_A to C
# through the kernel's filters), as the hexacopter does in
# bench_scenarios_vcan0; the 30 s profiles and the rotor failures fly in
# process (the same lockstep results; a rotor fault acts in the plant, not
# on the bus).
set(ACCEPT_SCENARIOS_AIRFRAMES_VCAN0 ${SC}/airframes/table1_short_iris.yaml ${SC}/airframes/table1_short_octo_x.yaml
  ${SC}/airframes/table1_short_x8.yaml)
add_test(NAME bench_airframes_vcan0 COMMAND bash ${ACCEPT} scenarios $<TARGET_FILE:hilbench> vcan0
  ${ACCEPT_SCENARIOS_AIRFRAMES_VCAN0})
add_test(NAME bench_scenarios_vcan1 COMMAND bash ${ACCEPT} scenarios $<TARGET_FILE:hilbench> vcan1 ${ACCEPT_SCENARIOS_VCAN1})
add_test(NAME bench_rerun_identical_vcan COMMAND bash ${ACCEPT} rerun $<TARGET_FILE:hilbench> vcan0 ${SC}/paper/attitude_steps.yaml)
add_test(NAME bench_controller_killed_vcan COMMAND bash ${ACCEPT} killed $<TARGET_FILE:hilbench>
  $<TARGET_FILE:hilbench_controller_node> vcan1 ${SC}/paper/table1_proposed.yaml
  ${PROJECT_SOURCE_DIR}/controller_under_test/gains/paper_smc_dob_pid.yaml)
# A statistical scenario's seeds one after another on one interface.
add_test(NAME bench_statistical_vcan1 COMMAND bash ${ACCEPT} statistical $<TARGET_FILE:hilbench> vcan1
  ${SC}/paper/table1_proposed_statistical.yaml ${SC}/statistics/statistical_near_limit.yaml)
set_tests_properties(bench_scenarios_vcan0 bench_scenarios_vcan1 bench_rerun_identical_vcan bench_controller_killed_vcan
  bench_statistical_vcan1 bench_airframes_vcan0 PROPERTIES LABELS vcan TIMEOUT 900)
set_tests_properties(bench_scenarios_vcan0 bench_rerun_identical_vcan bench_airframes_vcan0 PROPERTIES RESOURCE_LOCK vcan0)
set_tests_properties(bench_scenarios_vcan1 bench_controller_killed_vcan bench_statistical_vcan1 PROPERTIES RESOURCE_LOCK vcan1)
# Plots are made by the in-process run of the same scenarios; over vcan (in
# the emulated VM) gnuplot would only add minutes.
set_tests_properties(bench_scenarios_vcan0 bench_scenarios_vcan1 bench_airframes_vcan0 PROPERTIES
  ENVIRONMENT "ACCEPT_RUN_ARGS=--no-plots" COST 50)
set_tests_properties(bench_scenarios_virtual bench_bad_scenarios bench_rerun_identical_virtual PROPERTIES TIMEOUT 300)

# protocol: dronecan, the bench as the vehicle's ESCs and sensors and the
# node as a DroneCAN flight controller: lockstep, realtime and the ESCs'
# command timeout, compared with the bench protocol's run of the same
# scenario. In process with the 30 s Table 1 run; over vcan0 (a separate
# node process, the kernel's 29-bit filters) with its 7 s version.
add_test(NAME bench_dronecan_virtual COMMAND bash ${ACCEPT} dronecan $<TARGET_FILE:hilbench> virtual
  ${SC}/dronecan/table1_lockstep.yaml ${SC}/dronecan/table1_short_rt.yaml ${SC}/dronecan/command_timeout.yaml
  ${SC}/paper/table1_proposed.yaml)
add_test(NAME bench_dronecan_vcan0 COMMAND bash ${ACCEPT} dronecan $<TARGET_FILE:hilbench> vcan0
  ${SC}/dronecan/table1_short.yaml ${SC}/dronecan/table1_short_rt.yaml ${SC}/dronecan/command_timeout.yaml
  ${SC}/paper/table1_proposed_short.yaml)
set_tests_properties(bench_dronecan_virtual PROPERTIES TIMEOUT 120)
set_tests_properties(bench_dronecan_vcan0 PROPERTIES LABELS vcan TIMEOUT 300 RESOURCE_LOCK "vcan0;vcan1")

# Real-time mode over the in-process bus and over vcan0.
# The gate asserts mechanism (what the bench measured and reported adds up),
# not the speed of a shared, emulated machine: budgets live in ./hil perf.
add_test(NAME bench_realtime_virtual COMMAND bash ${ACCEPT} realtime $<TARGET_FILE:hilbench> virtual ${SC}/realtime/attitude_steps_rt.yaml)
add_test(NAME bench_realtime_vcan COMMAND bash ${ACCEPT} realtime $<TARGET_FILE:hilbench> vcan0 ${SC}/realtime/attitude_steps_rt.yaml)
set_tests_properties(bench_realtime_virtual PROPERTIES TIMEOUT 120 ENVIRONMENT "ACCEPT_RUN_ARGS=--no-plots")
set_tests_properties(bench_realtime_vcan PROPERTIES LABELS vcan TIMEOUT 300 ENVIRONMENT "ACCEPT_RUN_ARGS=--no-plots"
  RESOURCE_LOCK "vcan0;vcan1")

# SIGINT/SIGTERM stop a run cleanly (incomplete, nothing lost); a SIGKILLed
# bench leaves whole files and an incomplete summary.
add_test(NAME bench_sigint_virtual COMMAND bash ${ACCEPT} signal $<TARGET_FILE:hilbench> virtual INT ${SC}/paper/table1_proposed.yaml)
add_test(NAME bench_sigterm_vcan COMMAND bash ${ACCEPT} signal $<TARGET_FILE:hilbench> vcan0 TERM ${SC}/paper/table1_proposed.yaml)
add_test(NAME bench_sigkill_bench_vcan COMMAND bash ${ACCEPT} bench-killed $<TARGET_FILE:hilbench> vcan1 ${SC}/paper/table1_proposed.yaml)
# In process the outputs are written through shared mappings (mapped_log.hpp)
# and their keeper process cuts them to the last committed period; in the VM
# (9p) they fall back to write(2): both paths meet the same check.
add_test(NAME bench_sigkill_bench_virtual COMMAND bash ${ACCEPT} bench-killed $<TARGET_FILE:hilbench> virtual ${SC}/paper/table1_proposed.yaml)
set_tests_properties(bench_sigint_virtual bench_sigkill_bench_virtual PROPERTIES TIMEOUT 120)
# signals.mcap of the in-process runs read back by @mcap/core (npm): every
# scenario of the suite, the interrupted run (footer written) and the killed
# one (recovered up to its last complete chunk).
set(MCAP_CHECK "${CMAKE_CURRENT_SOURCE_DIR}/mcap/run.sh ${CMAKE_CURRENT_BINARY_DIR}/npm_mcap")
set_tests_properties(bench_scenarios_virtual bench_sigint_virtual bench_sigkill_bench_virtual PROPERTIES
  ENVIRONMENT "HILBENCH_MCAP_CHECK=${MCAP_CHECK}")
# The checker itself: a clean run passes, six planted defects fail it.
add_test(NAME bench_mcap_checker_plants COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap/plant_test.sh
  $<TARGET_FILE:hilbench> ${SC}/paper/table1_proposed_short.yaml ${CMAKE_CURRENT_BINARY_DIR}/mcap_plants)
set_tests_properties(bench_mcap_checker_plants PROPERTIES TIMEOUT 120 LABELS "npm;checkers"
  ENVIRONMENT "MCAP_NPM_DIR=${CMAKE_CURRENT_BINARY_DIR}/npm_mcap")
set_tests_properties(bench_sigterm_vcan bench_sigkill_bench_vcan PROPERTIES LABELS vcan TIMEOUT 300)
set_tests_properties(bench_sigterm_vcan PROPERTIES RESOURCE_LOCK vcan0)
# Its scratch stays in /tmp: in the VM that is 9p, where the logs take the
# write(2) fallback (the other VM tests use the guest's tmpfs, acceptance.sh).
set_tests_properties(bench_sigkill_bench_vcan PROPERTIES RESOURCE_LOCK vcan1 ENVIRONMENT ACCEPT_TMPDIR=/tmp)

# Sweeps: Table 3's K1 grid with two workers, in process and over vcan0 and
# vcan1 (one worker each); a bad sweep file is refused before anything runs.
add_test(NAME bench_sweep_virtual COMMAND bash ${ACCEPT} sweep $<TARGET_FILE:hilbench> virtual 2 5 ${SC}/paper/table3_k1_sweep.yaml)
add_test(NAME bench_sweep_montecarlo_virtual COMMAND bash ${ACCEPT} sweep $<TARGET_FILE:hilbench> virtual 2 20 ${SC}/sweeps/gust_seeds_20.yaml)
add_test(NAME bench_sweep_vcan COMMAND bash ${ACCEPT} sweep $<TARGET_FILE:hilbench> vcan0,vcan1 2 4
  ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_two_interfaces.yaml)
# Pooled workers (the default): the same runs as a process per run; a
# worker that dies costs its run (exit 3) and no other; a SIGTERM ends the
# sweep with its runs in flight marked incomplete and no worker left.
add_test(NAME bench_sweep_pool_virtual COMMAND bash ${ACCEPT} sweep-pool $<TARGET_FILE:hilbench> ${SC}/paper/table3_k1_sweep.yaml)
add_test(NAME bench_sweep_crash_virtual COMMAND bash ${ACCEPT} sweep-crash $<TARGET_FILE:hilbench> ${SC}/paper/table3_k1_sweep.yaml)
add_test(NAME bench_sweep_signal_virtual COMMAND bash ${ACCEPT} sweep-signal $<TARGET_FILE:hilbench>
  ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_long_runs.yaml)
set_tests_properties(bench_sweep_pool_virtual bench_sweep_crash_virtual bench_sweep_signal_virtual PROPERTIES TIMEOUT 300)
add_test(NAME bench_sweep_bad COMMAND bash ${ACCEPT} sweep-bad $<TARGET_FILE:hilbench> ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_sweep_target.yaml
  ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_sweep_run.yaml ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_sweep_runs.yaml
  ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_sweep_late_run.yaml)
# Inputs nobody shipped (directories, FIFOs, oversized files, contradicting
# options, a missing interface, a refused --out, a long recorded reference).
add_test(NAME bench_bad_inputs COMMAND bash ${ACCEPT} inputs $<TARGET_FILE:hilbench> ${SC}/paper/attitude_steps.yaml)
set_tests_properties(bench_bad_inputs PROPERTIES TIMEOUT 120)
set_tests_properties(bench_sweep_virtual bench_sweep_montecarlo_virtual bench_sweep_bad PROPERTIES TIMEOUT 300)
set_tests_properties(bench_sweep_vcan PROPERTIES LABELS vcan TIMEOUT 600 RESOURCE_LOCK "vcan0;vcan1")

# Realtime over vcan0 with a netem qdisc delaying every frame by 2 ms.
add_test(NAME bench_realtime_netem_vcan COMMAND bash ${ACCEPT} netem $<TARGET_FILE:hilbench> vcan0 2ms ${SC}/realtime/netem_delay_rt.yaml)
set_tests_properties(bench_realtime_netem_vcan PROPERTIES LABELS vcan TIMEOUT 300 RESOURCE_LOCK "vcan0;vcan1")

# Label "threads": exercised threads (virtual bus, node thread); ./hil test
# runs these under ThreadSanitizer (preset tsan).
# Under TSan a shorter list: the threaded paths (bench thread, node thread,
# virtual bus, fault injector) are the same in every scenario.
add_test(NAME bench_scenarios_threads_virtual COMMAND bash ${ACCEPT} scenarios $<TARGET_FILE:hilbench> virtual
  ${SC}/paper/attitude_steps.yaml ${SC}/faults/duplicate.yaml ${SC}/faults/reorder.yaml ${SC}/faults/delay_1ms.yaml
  ${SC}/faults/controller_silence.yaml ${SC}/paper/relay_autotune.yaml)
# --inproc threaded: in process, the bench calls the node inline by default;
# the node-thread path (virtual bus, node thread) is what TSan must see.
set_tests_properties(bench_scenarios_threads_virtual PROPERTIES TIMEOUT 300
  ENVIRONMENT "ACCEPT_RUN_ARGS=--no-plots --inproc threaded")
# The two in-process paths give the same run, frame for frame.
add_test(NAME bench_inproc_paths_identical_virtual COMMAND bash ${ACCEPT} inproc-paths $<TARGET_FILE:hilbench>
  ${SC}/faults/drop_10pct.yaml)
# The same on the DroneCAN bus, with every fault kind that can lose a
# transfer: the bench's pairing of answers to RawIMU transfers does not
# depend on when the node's frames arrive.
add_test(NAME bench_inproc_paths_identical_dronecan_virtual COMMAND bash ${ACCEPT} inproc-paths $<TARGET_FILE:hilbench>
  ${SC}/dronecan/faults.yaml)
add_test(NAME bench_statistical_threads_virtual COMMAND bash ${ACCEPT} statistical_threads $<TARGET_FILE:hilbench>
  ${SC}/statistics/statistical_near_limit.yaml)
set_property(TEST bench_scenarios_threads_virtual bench_rerun_identical_virtual bench_sigint_virtual
  bench_statistical_threads_virtual APPEND PROPERTY LABELS threads)
set_tests_properties(bench_smoke_vcan_tests PROPERTIES RESOURCE_LOCK vcan0)

# Controller and interface faults over CAN (the fault-acceptance table,
# docs/reliability.md): the node SIGSTOPped for 0.5 s, the node killed and
# restarted, the interface taken down mid-run.
set(NODE_GAINS ${PROJECT_SOURCE_DIR}/controller_under_test/gains/paper_smc_dob_pid.yaml)
add_test(NAME bench_node_stopped_vcan COMMAND bash ${ACCEPT} node-stop $<TARGET_FILE:hilbench>
  $<TARGET_FILE:hilbench_controller_node> vcan1 ${CMAKE_CURRENT_SOURCE_DIR}/data/node_stopped.yaml ${NODE_GAINS})
add_test(NAME bench_node_restarted_vcan COMMAND bash ${ACCEPT} node-restart $<TARGET_FILE:hilbench>
  $<TARGET_FILE:hilbench_controller_node> vcan1 ${CMAKE_CURRENT_SOURCE_DIR}/data/node_restarted.yaml ${NODE_GAINS})
add_test(NAME bench_iface_down_vcan COMMAND bash ${ACCEPT} iface-down $<TARGET_FILE:hilbench> vcan1 ${SC}/paper/table1_proposed.yaml)
set_tests_properties(bench_node_stopped_vcan bench_node_restarted_vcan bench_iface_down_vcan PROPERTIES
  LABELS vcan TIMEOUT 300 RESOURCE_LOCK vcan1)
# Real time: a stopped controller is counted as missing answers (mechanism).
add_test(NAME bench_realtime_node_stopped_vcan COMMAND bash ${ACCEPT} realtime-stop $<TARGET_FILE:hilbench>
  $<TARGET_FILE:hilbench_controller_node> vcan1 ${CMAKE_CURRENT_SOURCE_DIR}/data/node_stopped_rt.yaml ${NODE_GAINS})
set_tests_properties(bench_realtime_node_stopped_vcan PROPERTIES LABELS vcan TIMEOUT 300 RESOURCE_LOCK "vcan0;vcan1")

# No privilege at run time: a run as user nobody with every capability
# dropped, in process and over vcan0 (the VM runs as root, so it can drop).
add_test(NAME bench_unprivileged_virtual COMMAND bash ${ACCEPT} unprivileged $<TARGET_FILE:hilbench> virtual ${SC}/faults/delay_1ms.yaml)
add_test(NAME bench_unprivileged_vcan COMMAND bash ${ACCEPT} unprivileged $<TARGET_FILE:hilbench> vcan0 ${SC}/faults/delay_1ms.yaml)
set_tests_properties(bench_unprivileged_virtual PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
set_tests_properties(bench_unprivileged_vcan PROPERTIES LABELS vcan TIMEOUT 300 RESOURCE_LOCK vcan0)

# hilbench perf runs end to end (short durations; the real figures come from
# ./hil perf, docs/performance.md).
add_test(NAME bench_perf_smoke_virtual COMMAND bash ${ACCEPT} perf $<TARGET_FILE:hilbench> virtual)
add_test(NAME bench_perf_smoke_vcan COMMAND bash ${ACCEPT} perf $<TARGET_FILE:hilbench> vcan0)
# Beside other tests: the smoke test checks that every section is
# measured, not what the figures are (those are ./hil perf's, on a quiet
# machine).
set_tests_properties(bench_perf_smoke_virtual PROPERTIES TIMEOUT 300)
set_tests_properties(bench_perf_smoke_vcan PROPERTIES LABELS vcan TIMEOUT 600 RESOURCE_LOCK "vcan0;vcan1" COST 37)

# summary.json's published schema: generated from the field tables, accepted
# by an independent validator for every shipped scenario, refusing planted faults.
add_test(NAME bench_summary_schema COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/schema_test.sh $<TARGET_FILE:hilbench>
  ${PROJECT_SOURCE_DIR}/bench/schema/summary.schema.json)
set_tests_properties(bench_summary_schema PROPERTIES TIMEOUT 300)

# The input files' published schemas (scenario, vehicle, gains, sweep):
# generated from the loaders' key tables, named by every shipped file,
# refusing what scenarios/bad/ and planted files hold where a schema can say it.
add_test(NAME bench_input_schemas COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/input_schema_test.sh $<TARGET_FILE:hilbench>
  ${PROJECT_SOURCE_DIR})
# Label checkers: these tests' subject is an independent reader's verdict on
# files hilbench writes (jsonschema, yaml-language-server, @mcap/core with
# planted defects); ./hil test runs them natively only, as an ASan run of
# them would exercise no code that the other ASan tests do not.
set_tests_properties(bench_input_schemas PROPERTIES TIMEOUT 180 LABELS checkers)
# And what an editor shows with it: yaml-language-server (npm), as VS Code runs it.
add_test(NAME bench_scenario_schema_editor COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/editor/run.sh ${PROJECT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/editor)
set_tests_properties(bench_scenario_schema_editor PROPERTIES LABELS "npm;checkers" TIMEOUT 300)

# The README's example verdict table is a real run's (compared by shape where
# it measures the machine).
add_test(NAME bench_readme_virtual COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.sh $<TARGET_FILE:hilbench>
  ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(bench_readme_virtual PROPERTIES TIMEOUT 120)

# Unit tests of the bench's parts (checks and verdicts, the fault injector,
# plant and sensor faults, sweep expansion, the typed summary), fed
# synthetic input; they link only the bench library.
hilbench_gtest(bench_unit_tests SOURCES unit/checks_test.cpp unit/faults_test.cpp unit/sweep_plan_test.cpp
  unit/summary_test.cpp unit/exchange_test.cpp unit/replay_test.cpp unit/exact_format_test.cpp unit/sweep_report_test.cpp
  LIBS hilbench::bench hilbench_test_support)
target_include_directories(bench_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench/src)

# The controller firmware on the emulated board (QEMU netduinoplus2, SLCAN
# into the kernel's slcan driver), against the double-precision node; and
# the bench and the node on two emulated SJA1000 adapters sharing one bus
# (with-vcan --can-adapters 2 gives can0 and can1).
if(HILBENCH_FIRMWARE)
  add_test(NAME bench_firmware_emulated_vcan COMMAND bash ${ACCEPT} firmware $<TARGET_FILE:hilbench>
    ${SC}/paper/table1_proposed_short.yaml ${SC}/airframes/table1_short_octo_x.yaml)
  # COST: ctest -j starts the costliest tests first. A fresh clone has no
  # timing history (Testing/Temporary/CTestCostData.txt), so the VM phase's
  # longest entry, this one (about 170 s, on its own interface), is named
  # here, and the other vcan tests fill the second lane beside it.
  set_tests_properties(bench_firmware_emulated_vcan PROPERTIES LABELS vcan TIMEOUT 900 COST 170)
endif()
add_test(NAME bench_sja1000_adapters_vcan COMMAND bash ${ACCEPT} adapters $<TARGET_FILE:hilbench>
  ${SC}/paper/table1_proposed_short.yaml ${SC}/realtime/attitude_steps_rt.yaml can0 can1)
set_tests_properties(bench_sja1000_adapters_vcan PROPERTIES LABELS vcan TIMEOUT 900 RESOURCE_LOCK "can0;can1")

# report.html in headless Chromium: DOM and screenshot checks on a
# run with an injected fault, with and without plots.
add_test(NAME bench_report_browser_virtual COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.sh
  $<TARGET_FILE:hilbench> ${SC}/faults/corrupt_bits.yaml ${SC}/paper/table3_k1_seeds.yaml ${SC}/dronecan/faults.yaml)
set_tests_properties(bench_report_browser_virtual PROPERTIES TIMEOUT 180)

# protocol: fd: the 1 kHz scenario in CAN FD containers, in
# process and over a real vcan0 (MTU 72) in lockstep and realtime, with its
# bus load in summary.json; the classic counterpart must fail its bus-load
# check.
add_test(NAME bench_fd_virtual COMMAND bash ${ACCEPT} fd $<TARGET_FILE:hilbench> virtual
  ${SC}/fd/attitude_steps_1khz_fd.yaml ${SC}/fd/attitude_steps_fd_rt.yaml ${SC}/fd/attitude_steps_1khz_classic.yaml)
add_test(NAME bench_fd_vcan COMMAND bash ${ACCEPT} fd $<TARGET_FILE:hilbench> vcan0
  ${SC}/fd/attitude_steps_1khz_fd.yaml ${SC}/fd/attitude_steps_fd_rt.yaml ${SC}/fd/attitude_steps_1khz_classic.yaml)
set_tests_properties(bench_fd_virtual PROPERTIES TIMEOUT 120)
set_tests_properties(bench_fd_vcan PROPERTIES LABELS vcan TIMEOUT 300 RESOURCE_LOCK vcan0 COST 47)

# hilbench run --live: a Foxglove client from npm (@foxglove/ws-protocol over
# ws) watches Table 1 paced to 3 s in process, and its 7 s version paced to
# 2.3 s over vcan0 in the VM (where the client's comparison of every message
# is what costs; the npm packages installed by the first, natively; the VM
# has no network), and
# receives every message, equal to signals.csv and bus.log; hostile clients
# against a running bench leave its verdict unchanged and are counted; the
# options refused before anything is written.
set(LIVE_NPM "LIVE_NPM_DIR=${CMAKE_CURRENT_BINARY_DIR}/npm_live")
add_test(NAME bench_live_virtual COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live/live_test.sh $<TARGET_FILE:hilbench> virtual
  ${SC}/paper/table1_proposed.yaml 10 ${CMAKE_CURRENT_BINARY_DIR}/live_virtual)
add_test(NAME bench_live_vcan0 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live/live_test.sh $<TARGET_FILE:hilbench> vcan0
  ${SC}/paper/table1_proposed_short.yaml 3 ${CMAKE_CURRENT_BINARY_DIR}/live_vcan0)
add_test(NAME bench_live_hostile_virtual COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live/hostile_test.sh $<TARGET_FILE:hilbench>
  ${SC}/paper/table1_proposed_short.yaml ${CMAKE_CURRENT_BINARY_DIR}/live_hostile)
add_test(NAME bench_live_options COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live/options_test.sh $<TARGET_FILE:hilbench>
  ${SC}/paper/table1_proposed_short.yaml ${SC}/realtime/attitude_steps_rt.yaml ${CMAKE_CURRENT_BINARY_DIR}/live_options)
set_tests_properties(bench_live_virtual bench_live_hostile_virtual PROPERTIES TIMEOUT 180 LABELS npm ENVIRONMENT "${LIVE_NPM}"
  RESOURCE_LOCK npm_live)
set_tests_properties(bench_live_vcan0 PROPERTIES TIMEOUT 300 LABELS vcan ENVIRONMENT "${LIVE_NPM}" RESOURCE_LOCK vcan0)
# The recorder ring, the server's thread and its queue under ThreadSanitizer.
set_property(TEST bench_live_virtual APPEND PROPERTY LABELS threads)
# docs/live.md's channel table is what `hilbench channels` prints, and the
# Foxglove layout plots only advertised fields.
add_test(NAME bench_live_channels_doc COMMAND bash -c
  "diff <(sed -n '/<!-- channels:begin -->/,/<!-- channels:end -->/p' \"$1\" | sed '1d;$d') <(\"$0\" channels)"
  $<TARGET_FILE:hilbench> ${PROJECT_SOURCE_DIR}/docs/live.md)
add_test(NAME bench_foxglove_layout COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/live/layout_check.py
  $<TARGET_FILE:hilbench> ${PROJECT_SOURCE_DIR}/bench/foxglove/hilbench_layout.json)
