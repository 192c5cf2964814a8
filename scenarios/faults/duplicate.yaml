# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Every frame in both directions duplicated for 1 s: counters catch the
# repeats on both sides; nothing is used twice.
name: fault_duplicate
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 5
references:
  roll_deg: [[0, 0], [1, 5], [3, 0]]
can_faults:
  - {kind: duplicate, start_s: 2, end_s: 3, probability: 1.0, seed: 23}
checks:
  - {kind: fault_detected, name: duplicates reported, max: 2}
  - {kind: deadline_misses, name: every step answered, max: 0}
