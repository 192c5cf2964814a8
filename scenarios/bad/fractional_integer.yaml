# A rotor number of 2.5 used to become rotor 2.
name: bad_fractional_integer
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 2
faults:
  - {kind: rotor_failure, at_s: 1, rotor: 2.5}
checks:
  - {kind: motor_limit, max: 1.0}
