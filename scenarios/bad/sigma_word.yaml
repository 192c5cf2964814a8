# sigma_Nm is a number of N*m or the word vehicle; nothing else.
name: bad_sigma_word
vehicle: ../../plant_model/vehicles/f550_sensor_path.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
disturbances:
  - {axis: roll, kind: dryden, sigma_Nm: vehicles, length_scale_m: 2.0, airspeed_mps: 6.0, seed: 1}
checks:
  - {kind: motor_limit, max: 1.0}
