# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# hilbench perf: the full lockstep loop at 1khz for 2000 periods (roll and
# pitch steps, light turbulence), timed against the transport floor measured
# in the same run. docs/performance.md.
name: perf_lockstep_1khz
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid_1khz.yaml}
mode: lockstep
duration_s: 2
control_period_s: 0.001
references:
  roll_deg:  [[0, 0], [0.2, 5], [0.8, 0]]
  pitch_deg: [[0, 0], [1.0, 5], [1.6, 0]]
disturbances:
  - {axis: roll, kind: dryden, sigma_Nm: 0.02, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 31}
checks:
  - {kind: deadline_misses, name: every step answered, max: 0}
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
