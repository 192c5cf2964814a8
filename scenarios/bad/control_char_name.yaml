# A check name with a control character: junit.xml could not hold it.
name: bad_control_char_name
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 1
checks:
  - {kind: motor_limit, name: "motors\x01ok", max: 1.0}
