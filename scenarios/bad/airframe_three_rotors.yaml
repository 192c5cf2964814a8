# The vehicle file airframe/three_rotors.yaml: refused with its file:line:column.
name: bad_airframe_three_rotors
vehicle: airframe/three_rotors.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/iris_smc_dob_pid.yaml}
duration_s: 1
checks:
  - {kind: motor_limit, max: 1.0}
