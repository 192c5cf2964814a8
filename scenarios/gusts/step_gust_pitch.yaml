# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# A sustained step torque on pitch from t = 1 s (0.2 N·m, like a payload
# shifted 2 cm): the observer's integral action removes the steady error.
name: gust_step_pitch
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 6
disturbances:
  - {axis: pitch, kind: step, amplitude_Nm: 0.2, start_s: 1}
checks:
  - {kind: max_abs_error, name: pitch excursion under 3 deg, axis: pitch, max: 3}
  - {kind: max_abs_error, name: pitch error under 1 deg once settled (chatter included), axis: pitch, max: 1.0, window_s: [4, 6]}
