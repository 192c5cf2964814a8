# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# 32 frames of foreign IDs per period for 2 s: kernel filters keep them from
# both the node and the bench; the loop is unaffected.
name: fault_foreign_flood
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 5
references:
  roll_deg: [[0, 0], [1, 5], [3, 0]]
can_faults:
  - {kind: foreign_flood, start_s: 1, end_s: 3, frames_per_period: 32}
checks:
  - {kind: deadline_misses, name: every step answered, max: 0}
  - {kind: max_abs_error, name: still tracks, axis: roll, max: 10}
