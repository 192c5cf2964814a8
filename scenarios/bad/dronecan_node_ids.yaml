# Bad: two simulated nodes with one node id (the IMU and ESC 1).
# Expected: exit 2, file:line:column, "expected distinct node ids".
name: dronecan_node_ids
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
protocol: dronecan
dronecan: {imu_node: 61}
duration_s: 1
checks:
  - {kind: motor_limit, max: 1.0}
