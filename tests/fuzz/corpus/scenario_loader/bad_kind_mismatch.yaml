name: bad_kind_mismatch
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: cascade_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
checks:
  - {kind: motor_limit, max: 1.0}
