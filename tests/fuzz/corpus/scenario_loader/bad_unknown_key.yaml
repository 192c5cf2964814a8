name: bad_unknown_key
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
duraton_s: 2
checks:
  - {kind: motor_limit, max: 1.0}
