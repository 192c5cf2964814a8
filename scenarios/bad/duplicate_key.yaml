# duration_s twice: the first value used to win silently.
name: bad_duplicate_key
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
duration_s: 100
checks:
  - {kind: motor_limit, max: 1.0}
