# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# 10 % of the controller's frames lost for 2 s: steps go unanswered and the
# plant holds the last commands; the loop still tracks.
name: fault_drop_10pct
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 5
references:
  roll_deg: [[0, 0], [1, 5], [3, 0]]
can_faults:
  - {kind: drop, start_s: 1, end_s: 3, probability: 0.1, direction: to_bench, seed: 21}
checks:
  - {kind: deadline_misses, name: some steps unanswered, max: 250}
  - {kind: deadline_misses, name: losses were injected, max: 0, expect: fail}
  - {kind: max_abs_error, name: still tracks, axis: roll, max: 10}
