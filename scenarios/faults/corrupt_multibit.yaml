# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Three-bit corruption of 5 % of the frames both ways for 1 s. The node
# reports e2e_error and the bench counts bad CRCs. CRC-8 SAE J1850 catches
# every 1- and 2-bit error of a frame, but not every 3-bit one: 198 of the
# 41664 3-bit patterns of an 8-byte frame pass it (0.48 %;
# CodecErrors.EveryTwoBitFlipIsDetected measures it). Such a frame is still
# subject to the range and reserved-bit checks. docs/reliability.md.
name: fault_corrupt_multibit
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 5
references:
  roll_deg: [[0, 0], [1, 5], [3, 0]]
can_faults:
  - {kind: corrupt, start_s: 2, end_s: 3, probability: 0.05, bits: 3, direction: both, seed: 26}
checks:
  - {kind: fault_detected, name: corruption reported within 5 periods, max: 5}
  - {kind: max_abs_error, name: still tracks, axis: roll, max: 10}
