# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Paper Table 1, "Proposed Method", compressed to 7 s as in
# paper/table1_proposed_short.yaml (the same steps one after another), with
# the bench as a DroneCAN vehicle:
# the controller reads ahrs.RawIMU, estimates its attitude from it, and
# drives the six ESCs with esc.RawCommand; the ESCs report esc.Status and
# the simulated nodes their NodeStatus, mag, baro and GNSS. Same references,
# turbulence, seeds and checks as paper/table1_proposed_short.yaml, so the
# two runs compare (docs/dronecan.md, "Against the bench protocol").
#
# In real time, as a board on can0 runs: the bench paces itself at 8 ms and
# its ESCs apply the latest RawCommand. The checks hold on any machine that
# runs the loop at all, as in realtime/attitude_steps_rt.yaml: a loaded
# machine's late periods are counted (deadline misses, command timeouts),
# not judged here.
name: dronecan_table1_short_rt
description: Table 1 proposed-method run in 7 s over DroneCAN, in real time
vehicle: ../../plant_model/vehicles/f550.yaml
controller:
  kind: smc_dob_pid
  gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml
mode: realtime
# Two seconds of silence (a stalled VM) end the run, not 50 ms.
silence_limit_periods: 250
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
  # The loop is closed (open, the attitude diverges by orders of magnitude);
  # how well it tracks in real time is the machine's: idle it matches the
  # lockstep run (18 deg^2), and ./hil perf keeps the timing budgets.
  - {kind: mse, name: attitude MSE closed-loop bound, axis: attitude, max: 200, window_s: [1, 7]}
  # Each RawIMU is answered with one RawCommand: 125 Hz idle; a loaded
  # machine's frames come late, not fewer, but the last ones may miss the
  # run's end.
  - {kind: esc_command_rate, name: RawCommand near the control rate, min: 50}
  - {kind: node_health, name: controller NodeStatus healthy, max: 0}
  - {kind: bus_load, name: bus load within half the bus, max: 50}
