# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# The controller falls silent at 2 s (all its frames lost): the bench detects
# it after silence_limit_periods, names the cause and the time, and fails.
name: fault_controller_silence
expect: fail
silence_limit_periods: 25
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 5
references:
  roll_deg: [[0, 0], [1, 5], [3, 0]]
can_faults:
  - {kind: silence, start_s: 2, end_s: 5}
checks:
  - {kind: deadline_misses, name: every step answered, max: 0}
