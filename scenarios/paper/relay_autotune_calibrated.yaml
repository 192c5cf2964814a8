# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# The relay test of relay_autotune.yaml (paper section 4.2, Fig. 6) on the
# calibrated vehicle (plant_model/vehicles/paper_calibrated.yaml, whose
# attitude_path_lag_s was fitted to this test by scenarios/paper/calibrate.sh
# on seeds 1-64). The checks hold the fit to the paper's identified model:
# Kp within 5 % of 0.9675, d within 15 % of 0.108 s. This is the fitted
# experiment, flown on a seed the fit never used, not a prediction:
# docs/paper_reproduction.md separates the two.
name: relay_autotune_calibrated
description: outer-loop relay test, Fig. 6, calibrated vehicle
vehicle: ../../plant_model/vehicles/paper_calibrated.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
control: relay_autotune
autotune: {beta: 4}
duration_s: 30
# No sensor noise; the seed sets the rotors' vibration phases (the sweep
# calibrated/relay_seeds.yaml varies it: how far the fit holds across them).
sensors: {seed: 1350}
checks:
  - {kind: autotune_completed, name: the relay identification finishes within 25 s, max: 25}
  - {kind: autotune_kp, name: Kp at least 0.9191 (paper 0.9675 - 5 %), min: 0.9191}
  - {kind: autotune_kp, name: Kp at most 1.0159 (paper 0.9675 + 5 %), max: 1.0159}
  - {kind: autotune_delay, name: d at least 0.0918 s (paper 0.108 s - 15 %), min: 0.0918}
  - {kind: autotune_delay, name: d at most 0.1242 s (paper 0.108 s + 15 %), max: 0.1242}
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: deadline_misses, name: every step answered, max: 0}
