name: bad_out_of_range
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
control_period_s: 5
checks:
  - {kind: motor_limit, max: 1.0}
