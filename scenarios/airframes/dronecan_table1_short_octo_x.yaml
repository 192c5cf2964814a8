# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# scenarios/dronecan/table1_short.yaml (Table 1's steps in 7 s, the bench as a
# DroneCAN vehicle) on the octo_x: 8 ESCs obey esc.RawCommand's 8 commands
# (esc_rotor 1..8, node ids 60..67) and report esc.Status; the node reads
# its airframe from the gains file, as a flight controller its parameters.
name: dronecan_table1_short_octo_x
description: Table 1's steps in 7 s over DroneCAN on the octo_x, lockstep
vehicle: ../../plant_model/vehicles/octo_x.yaml
controller:
  kind: smc_dob_pid
  gains: ../../controller_under_test/gains/octo_x_smc_dob_pid.yaml
mode: lockstep
protocol: dronecan
duration_s: 7
control_period_s: 0.008
metrics_window_s: [1, 7]
references:
  throttle: hover
  limit_deg: 15
  roll_deg:  [[0, 0], [1, 10], [2.5, -10], [4, 0]]
  pitch_deg: [[0, 0], [3, 10], [4.5, -10], [6, 0]]
  yaw_rate_dps: [[0, 0], [1.5, 20], [3.5, 0], [5, -20], [6.5, 0]]
disturbances:
  - {axis: roll,  kind: dryden, sigma_Nm: 0.04, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 1350}
  - {axis: pitch, kind: dryden, sigma_Nm: 0.04, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 1351}
  - {axis: yaw,   kind: dryden, sigma_Nm: 0.005, length_scale_m: 2.0, airspeed_mps: 6.0, seed: 1352}
sensors: {angle_noise_deg: 0.05, rate_noise_dps: 0.3, seed: 11}
checks:
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: mse, name: attitude MSE (eq. 24), axis: attitude, max: 25, window_s: [1, 7]}
  - {kind: max_abs_error, name: roll error bound, axis: roll, max: 25}
  - {kind: deadline_misses, name: every step answered, max: 0}
  - {kind: consecutive_lost, name: no lost answers, max: 0}
  - {kind: esc_command_rate, name: a RawCommand every control period (125 Hz), min: 124.9}
  - {kind: command_timeouts, name: no ESC timed out, max: 0}
  - {kind: node_health, name: controller NodeStatus healthy, max: 0}
  - {kind: bus_load, name: bus load within half the bus, max: 50}
