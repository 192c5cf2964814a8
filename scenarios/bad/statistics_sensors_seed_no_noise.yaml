# Bad: a statistical scenario whose seed key is sensors.seed, but with no
# sensor noise (no sensors: block) and a vehicle without a vibrating sensor
# path: every run would be the same run, and a pass-probability claim over
# copies of one sample is false. Expected: exit 2, file:line:column,
# "sensors.seed changes nothing in the run".
name: statistics_sensors_seed_no_noise
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
checks:
  - {kind: motor_limit, max: 1.0}
statistics:
  seeds: {keys: [sensors.seed]}
  require: {pass_probability: 0.9, confidence: 0.9}
