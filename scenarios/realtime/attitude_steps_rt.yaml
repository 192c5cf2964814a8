# Real-time mode: the bench paces itself on CLOCK_MONOTONIC deadlines at 8 ms
# and applies the latest commands it has (zero-order hold), as it would with
# a real flight board on can0. The bounds allow for the emulated VM that CI
# runs vcan0 in: there the plant alone needs ~1.6 ms of each 8 ms period,
# and runs have shown 0 to 82 deadline misses in 1000 periods and a roll
# steady-state error up to 2 deg (docs/performance.md). Broken pacing would
# miss most of the 1000.
name: attitude_steps_rt
description: roll and pitch steps in real time
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
mode: realtime
duration_s: 8
references:
  roll_deg:  [[0, 0], [1, 10], [4, 0]]
  pitch_deg: [[0, 0], [5, 10], [7, 0]]
checks:
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: steady_state_error, name: roll steady state, axis: roll, max: 3, window_s: [0.5, 4]}
  - {kind: deadline_misses, name: bench deadline misses (of 1000), max: 150}
  - {kind: latency_p99, name: sensor-to-command latency p99, max: 8000}
