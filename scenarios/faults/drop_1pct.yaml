# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# 1 % of the controller's frames lost for the whole run: a few steps go
# unanswered (the plant holds the last commands) and the loop tracks as if
# nothing happened.
name: fault_drop_1pct
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 5
references:
  roll_deg: [[0, 0], [1, 5], [3, 0]]
can_faults:
  - {kind: drop, start_s: 0, end_s: 5, probability: 0.01, direction: to_bench, seed: 25}
checks:
  - {kind: deadline_misses, name: some steps unanswered (at most 40 of 625), max: 40}
  - {kind: deadline_misses, name: losses were injected, max: 0, expect: fail}
  - {kind: max_abs_error, name: still tracks, axis: roll, max: 10}
