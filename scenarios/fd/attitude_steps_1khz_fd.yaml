# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# The paper's question of a faster inner loop: the SMC-DOB/PID
# cascade at 1 kHz, which the classic protocol cannot carry (8 frames a
# period: 108 % of a 1 Mbit/s bus, docs/protocol.md). In CAN FD each period
# is 2 frames, one container each way (can_protocol/container.hpp); at
# 1 Mbit/s nominal and 5 Mbit/s data that is about 28 % of the bus
# (summary.json protocol.bus_load_percent; the check below holds it under 70 %).
name: attitude_steps_1khz_fd
description: roll and pitch steps at 1 kHz over CAN FD containers, under turbulence
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid_1khz.yaml}
mode: lockstep
protocol: fd
bitrate_bps: 1000000
data_bitrate_bps: 5000000
duration_s: 4
control_period_s: 0.001
references:
  roll_deg:  [[0, 0], [0.5, 8], [2.0, 0]]
  pitch_deg: [[0, 0], [1.0, -8], [3.0, 0]]
disturbances:
  - {axis: roll, kind: dryden, sigma_Nm: 0.02, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 41}
checks:
  - {kind: deadline_misses, name: every step answered, max: 0}
  - {kind: consecutive_lost, name: no lost answers, max: 0}
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: mse, name: attitude MSE, axis: attitude, max: 10}
  - {kind: bus_load, name: bus load under 70 %, max: 70}
