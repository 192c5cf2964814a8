# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# hilbench perf: 60 s in real time at 125hz over the interface under test:
# latency histogram, deadline misses, period jitter. docs/performance.md.
name: perf_realtime_125hz
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
mode: realtime
# A start-up hiccup must not end the run: 1 s of silence (1000 periods at
# 1 kHz, 125 at 125 Hz) before the bench calls the controller silent.
silence_limit_periods: 125
duration_s: 60
control_period_s: 0.008
references:
  roll_deg:  [[0, 0], [5, 5], [20, 0], [35, -5], [50, 0]]
disturbances:
  - {axis: roll, kind: dryden, sigma_Nm: 0.02, length_scale_m: 2.0, airspeed_mps: 6.0, form: transverse, seed: 32}
checks:
  - {kind: deadline_misses, name: "bench deadline misses (target: 0 at 125 Hz)", max: 0}
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
