# protocol: fd carries CTRL_MOTORS_A and B only: eight rotors do not fit.
name: bad_airframe_fd_octo
vehicle: ../../plant_model/vehicles/octo_x.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/octo_x_smc_dob_pid.yaml}
protocol: fd
duration_s: 1
checks:
  - {kind: motor_limit, max: 1.0}
