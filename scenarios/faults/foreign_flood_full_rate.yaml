# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Foreign-ID flood at the full rate of a 1 Mbit/s bus for 2 s: 56 foreign
# frames per 8 ms period, which with the protocol's own 7-8 frames is about
# 8000 frames/s, more than a 1 Mbit/s bus carries (about 7400 worst-case
# 8-byte frames/s). Kernel filters keep them from both sides' sockets, so
# the loop is untouched.
name: fault_foreign_flood_full_rate
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 4
references:
  roll_deg: [[0, 0], [1, 5], [3, 0]]
can_faults:
  - {kind: foreign_flood, start_s: 1, end_s: 3, frames_per_period: 56}
checks:
  - {kind: deadline_misses, name: every step answered, max: 0}
  - {kind: max_abs_error, name: still tracks, axis: roll, max: 10}
