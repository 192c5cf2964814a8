name: bad_non_finite
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
references:
  roll_deg: [[0, 0], [1, .nan]]
checks:
  - {kind: motor_limit, max: 1.0}
