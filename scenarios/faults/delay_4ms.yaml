# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Every frame in both directions held 4 ms for 2 s. Lockstep waits for the
# answer, so the loop is unchanged; the sensor-to-command latency the bench
# measures grows by the two delays (> 8 ms), which the latency check sees.
name: fault_delay_4ms
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 4
references:
  roll_deg: [[0, 0], [1, 5], [3, 0]]
can_faults:
  - {kind: delay, start_s: 1, end_s: 3, delay_s: 0.004, direction: both}
checks:
  - {kind: deadline_misses, name: every step answered, max: 0}
  - {kind: latency_p99, name: the delay is measured (p99 above 8 ms), max: 8000, expect: fail}
  - {kind: max_abs_error, name: still tracks, axis: roll, max: 10}
