# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Real-time mode: the bench paces itself on CLOCK_MONOTONIC deadlines at 8 ms
# and applies the latest commands it has (zero-order hold), as it would with
# a real flight board on can0.
#
# The gate asserts what the bench measures and reports, not how fast the
# machine is: on a shared, emulated CI machine deadline misses, latency and
# even tracking depend on the load (163 misses and a 4.7 deg roll error
# have been seen under one busy process). The checks below hold on any machine that
# runs the loop at all; acceptance.sh (mode realtime) checks the counts for
# consistency: every period recorded, the latency histogram holding every
# answered period, overruns counted. Budgets (deadline misses, latency) are
# measured by ./hil perf and kept in docs/performance.md.
name: attitude_steps_rt
description: roll and pitch steps in real time (mechanism checks)
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
mode: realtime
# Two seconds of silence (a stalled VM) end the run, not 50 ms.
silence_limit_periods: 250
duration_s: 8
references:
  roll_deg:  [[0, 0], [1, 10], [4, 0]]
  pitch_deg: [[0, 0], [5, 10], [7, 0]]
checks:
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  # Above 0: measured, from the timestamps. Not a speed budget: in process
  # the median is about 4 us in real time and 0.9 us in lockstep on the CI
  # machine kind, so the floor is 0.1 us, not 1.
  - {kind: latency_p50, name: latency measured from socket timestamps (above 0), min: 0.1}
