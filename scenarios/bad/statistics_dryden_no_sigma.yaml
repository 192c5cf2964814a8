# Bad: a statistical scenario seeding a dryden disturbance whose sigma_Nm
# is 0: its seed draws nothing. Expected: exit 2, file:line:column,
# "disturbances.0.seed changes nothing in the run".
name: statistics_dryden_no_sigma
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
disturbances:
  - {axis: roll, kind: dryden, sigma_Nm: 0, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 5}
checks:
  - {kind: motor_limit, max: 1.0}
statistics:
  seeds: {keys: [disturbances.0.seed]}
  require: {pass_probability: 0.9, confidence: 0.9}
