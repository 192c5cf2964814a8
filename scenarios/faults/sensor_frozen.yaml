# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# The whole sensor set freezes for 1 s at t = 1.2 s, in the middle of a 10
# deg roll step: frames keep coming with fresh counters but the same values.
# Neither the node nor the bench detects a frozen value (a still, noise-free
# hover legitimately repeats values), so the controller flies blind and the
# roll runs away. This scenario records that limitation: the fault is NOT
# detected, and tracking fails (both checks expect failure).
name: fault_sensor_frozen
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 4
references:
  roll_deg: [[0, 0], [1, 10], [3, 0]]
faults:
  - {kind: sensor_freeze, at_s: 1.2, duration_s: 1.0}
checks:
  - {kind: fault_detected, name: the frozen sensor is reported (not expected), max: 50, expect: fail}
  - {kind: max_abs_error, name: roll within 5 deg of its reference (not expected while frozen), axis: roll, max: 5, window_s: [1.2, 2.2], expect: fail}
