# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# CAN FD containers in realtime: the paper's 125 Hz loop in
# 2 CAN FD frames a period, against the wall clock. 125 Hz, not 1 kHz: a
# realtime 1 kHz loop needs a machine that keeps a 1 ms period, which the
# emulated CI VM does not (docs/performance.md, real time); the 1 kHz FD
# loop runs in lockstep (attitude_steps_1khz_fd.yaml). No deadline or
# tracking checks: the realtime run shows the protocol working on the wire.
# Under load a realtime loop misses deadlines and tracks worse (212 of 500
# periods missed and an attitude MSE of 50 deg^2 have been seen on a busy
# emulated machine), so a tracking limit here would judge the machine, not
# the protocol; how well a machine keeps time is for ./hil perf.
name: attitude_steps_fd_rt
description: roll and pitch steps at 125 Hz in realtime over CAN FD containers
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
mode: realtime
protocol: fd
# Two seconds of silence (a stalled VM) end the run, not 50 ms.
silence_limit_periods: 250
duration_s: 4
control_period_s: 0.008
references:
  roll_deg:  [[0, 0], [0.5, 8], [2.0, 0]]
  pitch_deg: [[0, 0], [1.0, -8], [3.0, 0]]
checks:
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  # Above 0: measured from the socket timestamps of the containers.
  - {kind: latency_p50, name: latency measured from socket timestamps (above 0), min: 0.1}
  - {kind: bus_load, name: bus load under 70 %, max: 70}
