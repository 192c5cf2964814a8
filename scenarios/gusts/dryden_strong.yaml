# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Strong Dryden turbulence (twice Table 1's sigma) on the proposed
# SMC-DOB/PID controller: attitude stays within 15 deg. The same wind on the
# cascade-PID baseline is dryden_strong_pid.yaml (expected to fail).
name: gust_dryden_strong
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 10
disturbances:
  - {axis: roll,  kind: dryden, sigma_Nm: 0.08, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 501}
  - {axis: pitch, kind: dryden, sigma_Nm: 0.08, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 502}
checks:
  - {kind: max_abs_error, name: attitude within 15 deg, axis: attitude, max: 15}
