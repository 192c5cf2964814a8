# CAN FD containers in realtime: the paper's 125 Hz loop in
# 2 CAN FD frames a period, against the wall clock. 125 Hz, not 1 kHz: a
# realtime 1 kHz loop needs a machine that keeps a 1 ms period, which the
# emulated CI VM does not (docs/performance.md, real time); the 1 kHz FD
# loop runs in lockstep (attitude_steps_1khz_fd.yaml). No deadline checks:
# the realtime run shows the protocol working on the wire; how well a
# machine keeps time is for ./hil perf.
name: attitude_steps_fd_rt
description: roll and pitch steps at 125 Hz in realtime over CAN FD containers
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
mode: realtime
protocol: fd
duration_s: 4
control_period_s: 0.008
references:
  roll_deg:  [[0, 0], [0.5, 8], [2.0, 0]]
  pitch_deg: [[0, 0], [1.0, -8], [3.0, 0]]
checks:
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: mse, name: attitude MSE, axis: attitude, max: 25}
  - {kind: bus_load, name: bus load under 70 %, max: 70}
