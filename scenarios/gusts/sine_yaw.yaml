# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# A 0.5 Hz sinusoidal yaw torque (0.05 N·m): the yaw-rate loop holds r near 0.
name: gust_sine_yaw
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 6
disturbances:
  - {axis: yaw, kind: sine, amplitude_Nm: 0.05, frequency_hz: 0.5, phase_deg: 0}
checks:
  - {kind: max_abs_error, name: yaw rate within 5 deg/s, axis: yaw_rate, max: 5}
