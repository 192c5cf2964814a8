# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# The counterpart of attitude_steps_1khz_fd.yaml on the classic protocol:
# the same 1 kHz loop in 8 classic frames a period needs 108 % of a
# 1 Mbit/s bus (worst-case stuffing, docs/protocol.md), so its bus-load
# check fails. In lockstep the run itself still completes (the bench does
# not simulate arbitration); on a real 1 Mbit/s bus it could not.
expect: fail
name: attitude_steps_1khz_classic
description: "the same 1 kHz run over the classic protocol, 8 frames a period: too much for a 1 Mbit/s bus"
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid_1khz.yaml}
mode: lockstep
protocol: classic
bitrate_bps: 1000000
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
