# Bad: a statistics seed key that names a disturbance without a seed (a
# step has none). Expected: exit 2, file:line:column, "only a dryden
# disturbance has a seed".
name: statistics_seed_key
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
disturbances:
  - {axis: roll, kind: step, start_s: 0.5, amplitude_Nm: 0.1}
checks:
  - {kind: motor_limit, max: 1.0}
statistics:
  seeds: {keys: [disturbances.0.seed]}
  require: {pass_probability: 0.95, confidence: 0.9}
