# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Strong Dryden turbulence (twice Table 1's sigma) on the cascade-PID
# baseline: its weak inner loop (Table 2's gains taken in SI) lets roll and
# pitch swing past 15 deg. This scenario expects that failure; the same wind
# on the proposed controller is dryden_strong.yaml.
name: gust_dryden_strong_pid
expect: fail
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: cascade_pid, gains: ../../controller_under_test/gains/baseline_cascade_pid.yaml}
duration_s: 10
disturbances:
  - {axis: roll,  kind: dryden, sigma_Nm: 0.08, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 501}
  - {axis: pitch, kind: dryden, sigma_Nm: 0.08, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 502}
checks:
  - {kind: max_abs_error, name: attitude within 15 deg, axis: attitude, max: 15}
