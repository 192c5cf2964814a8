# Bad: the name would become part of the default output path
# (out/NAME-TIME), so it may not hold path separators.
name: ../../etc/hilbench
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
checks:
  - {kind: motor_limit, max: 1}
