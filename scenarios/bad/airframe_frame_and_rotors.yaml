# The vehicle file airframe/frame_and_rotors.yaml: refused with its file:line:column.
name: bad_airframe_frame_and_rotors
vehicle: airframe/frame_and_rotors.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/iris_smc_dob_pid.yaml}
duration_s: 1
checks:
  - {kind: motor_limit, max: 1.0}
