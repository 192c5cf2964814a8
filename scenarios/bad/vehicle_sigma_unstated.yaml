# sigma_Nm: vehicle on a vehicle file that states no turbulence_sigma_Nm.
name: bad_vehicle_sigma_unstated
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
disturbances:
  - {axis: roll, kind: dryden, sigma_Nm: vehicle, length_scale_m: 2.0, airspeed_mps: 6.0, seed: 1}
checks:
  - {kind: motor_limit, max: 1.0}
