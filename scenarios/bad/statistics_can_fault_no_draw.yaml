# Bad: a statistical scenario seeding a CAN fault that draws nothing (a
# drop of every frame in its window: probability 1). Expected: exit 2,
# file:line:column, "can_faults.0.seed changes nothing in the run".
name: statistics_can_fault_no_draw
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
can_faults:
  - {kind: drop, start_s: 0.5, end_s: 0.52, probability: 1, direction: to_bench, seed: 3}
checks:
  - {kind: motor_limit, max: 1.0}
statistics:
  seeds: {keys: [can_faults.0.seed]}
  require: {pass_probability: 0.9, confidence: 0.9}
