# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# The CAN faults on DroneCAN frames: the 7 s Table 1 run with frames
# dropped, corrupted, duplicated and reordered. A lost frame of a
# multi-frame transfer loses the transfer: a RawIMU of 7 frames at a 2 %
# frame loss is lost 13 % of the time, and that period goes unanswered
# (held); a duplicated frame is set aside by its toggle bit and costs
# nothing. In lockstep the bench knows at once which answers cannot come,
# so the run is the same on any machine and any interface.
#
# Otherwise as the Table 1 run compressed to 7 s as in
# paper/table1_proposed_short.yaml (the same steps one after another), with
# the bench as a DroneCAN vehicle:
# the controller reads ahrs.RawIMU, estimates its attitude from it, and
# drives the six ESCs with esc.RawCommand; the ESCs report esc.Status and
# the simulated nodes their NodeStatus, mag, baro and GNSS. Same references,
# turbulence, seeds and checks as paper/table1_proposed_short.yaml, so the
# two runs compare (docs/dronecan.md, "Against the bench protocol").
name: dronecan_faults
description: drop, corrupt, duplicate and reorder on the DroneCAN bus, lockstep
vehicle: ../../plant_model/vehicles/f550.yaml
controller:
  kind: smc_dob_pid
  gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml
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
can_faults:
  - {kind: drop, start_s: 1, end_s: 6, probability: 0.02, seed: 21}
  - {kind: corrupt, start_s: 1, end_s: 6, probability: 0.01, bits: 2, seed: 22}
  - {kind: duplicate, start_s: 1, end_s: 6, probability: 0.05, seed: 23}
  - {kind: reorder, direction: to_bench, start_s: 1, end_s: 6, probability: 0.02, seed: 24}
checks:
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: mse, name: attitude MSE (eq. 24), axis: attitude, max: 40, window_s: [1, 7]}
  # Single lost periods are held; none lasts the ESCs' 0.2 s timeout.
  - {kind: command_timeouts, name: no ESC timed out, max: 0}
  - {kind: consecutive_lost, name: lost answers stay short, max: 5}
  - {kind: deadline_misses, name: some periods went unanswered, min: 1}
  # The reference channel's frames are hit too: the controller sees their
  # counters jump (E2E) and its NodeStatus says WARNING, no worse.
  - {kind: node_health, name: controller NodeStatus at worst WARNING, max: 1}
