# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Single-bit corruption of 30 % of the bench's frames for 1 s: the node's CRC
# check rejects them and reports e2e_error in its next status.
name: fault_corrupt_bits
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 5
references:
  roll_deg: [[0, 0], [1, 5], [3, 0]]
can_faults:
  - {kind: corrupt, start_s: 2, end_s: 3, probability: 0.3, bits: 1, direction: to_controller, seed: 22}
checks:
  - {kind: fault_detected, name: corruption reported within 2 periods, max: 2}
  - {kind: max_abs_error, name: still tracks, axis: roll, max: 10}
