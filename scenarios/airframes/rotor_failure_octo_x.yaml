# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Rotor 1 fails (its ESC output forced to zero) at t = 3 s in a level
# hover under the Table 1 turbulence. Surviving it means the attitude stays
# within 25 deg of level after the failure (the bound of Table 1's roll
# error check, scenarios/paper/table1_proposed.yaml); the MSE after the
# failure is in summary.json and docs/controller.md, not judged.
name: rotor_failure_octo_x
description: rotor 1 fails in hover on the octo_x
vehicle: ../../plant_model/vehicles/octo_x.yaml
controller:
  kind: smc_dob_pid
  gains: ../../controller_under_test/gains/octo_x_smc_dob_pid.yaml
mode: lockstep
duration_s: 10
control_period_s: 0.008
references:
  throttle: hover
  roll_deg:  [[0, 0]]
  pitch_deg: [[0, 0]]
  yaw_rate_dps: [[0, 0]]
disturbances:
  - {axis: roll,  kind: dryden, sigma_Nm: 0.04, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 1350}
  - {axis: pitch, kind: dryden, sigma_Nm: 0.04, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 1351}
sensors: {angle_noise_deg: 0.05, rate_noise_dps: 0.3, seed: 11}
faults:
  - {kind: rotor_failure, at_s: 3, rotor: 1}
checks:
  - {kind: max_abs_error, name: roll held within 25 deg of level after the failure, axis: roll, max: 25, window_s: [3, 10]}
  - {kind: max_abs_error, name: pitch held within 25 deg of level after the failure, axis: pitch, max: 25, window_s: [3, 10]}
  - {kind: deadline_misses, name: every step answered, max: 0}
