# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# A discrete 1-cosine gust on roll while hovering level: 0.3 N·m peak over
# 0.5 s (about a quarter of the roll authority). The disturbance observer
# must take most of it: the roll excursion stays under 3 deg (signals.csv
# and plots/disturbance.png show d_hat against the true torque). The sign()
# switching law leaves a slowly decaying
# +-0.8 deg oscillation after the gust (none before it: sensors are ideal
# here), which the second check bounds.
name: gust_one_cosine_roll
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 5
disturbances:
  - {axis: roll, kind: one_minus_cosine, amplitude_Nm: 0.3, duration_s: 0.5, start_s: 1}
checks:
  - {kind: max_abs_error, name: roll excursion under 3 deg, axis: roll, max: 3}
  - {kind: max_abs_error, name: residual oscillation under 1 deg after the gust, axis: roll, max: 1.0, window_s: [2, 5]}
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
