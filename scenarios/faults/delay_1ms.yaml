# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Every frame to the controller held 1 ms for the whole run: lockstep waits,
# so tracking is unchanged, and every step is still answered.
name: fault_delay_1ms
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 3
references:
  roll_deg: [[0, 0], [1, 5]]
can_faults:
  - {kind: delay, start_s: 0, end_s: 3, delay_s: 0.001, direction: to_controller}
checks:
  - {kind: deadline_misses, name: every step answered, max: 0}
  - {kind: latency_p99, name: the delay is measured (p99 above 1 ms), max: 1000, expect: fail}
  - {kind: max_abs_error, name: still tracks, axis: roll, max: 10}
