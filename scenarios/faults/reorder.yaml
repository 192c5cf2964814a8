# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# 20 % of the bench's frames overtaken by the next one for 1 s. A SYNC that
# overtakes its SETPOINT closes an incomplete set: the node flags the input
# stale and holds (failsafe), and its status says so within 2 periods.
name: fault_reorder
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 4
references:
  roll_deg: [[0, 0], [1, 5], [3, 0]]
can_faults:
  - {kind: reorder, start_s: 2, end_s: 3, probability: 0.2, direction: to_controller, seed: 24}
checks:
  - {kind: fault_detected, name: reordering reported within 2 periods, max: 2}
  - {kind: max_abs_error, name: still tracks, axis: roll, max: 10}
