# Bad: the ESC-to-rotor map names a rotor twice. Expected: exit 2,
# file:line:column, "expected each rotor once".
name: dronecan_esc_rotor
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
protocol: dronecan
dronecan:
  esc_rotor: [1, 2, 3, 4, 5, 5]
duration_s: 1
checks:
  - {kind: motor_limit, max: 1.0}
