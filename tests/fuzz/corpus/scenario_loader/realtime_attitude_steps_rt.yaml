# Real-time mode: the bench paces itself on CLOCK_MONOTONIC deadlines at 8 ms
# and applies the latest commands it has (zero-order hold), as it would with
# a real flight board on can0. The bounds allow for the emulated VM that CI
# runs vcan0 in; docs/performance.md has the measured figures.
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
  - {kind: steady_state_error, name: roll steady state, axis: roll, max: 1.5, window_s: [0.5, 4]}
  - {kind: deadline_misses, name: bench deadline misses (of 1000), max: 20}
  - {kind: latency_p99, name: sensor-to-command latency p99, max: 8000}
