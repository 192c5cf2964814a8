# Rotor 5 of a quad: the iris has rotors 1-4.
name: bad_airframe_rotor_fault_index
vehicle: ../../plant_model/vehicles/iris.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/iris_smc_dob_pid.yaml}
duration_s: 2
faults:
  - {kind: rotor_failure, at_s: 1, rotor: 5}
checks:
  - {kind: motor_limit, max: 1.0}
