# The vehicle file airframe/no_yaw.yaml: refused with its file:line:column.
name: bad_airframe_no_yaw
vehicle: airframe/no_yaw.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/iris_smc_dob_pid.yaml}
duration_s: 1
checks:
  - {kind: motor_limit, max: 1.0}
