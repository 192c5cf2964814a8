# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Real time with a kernel-level delay: run with `tc qdisc add dev vcan0 root
# netem delay 2ms` in place (the bench_realtime_netem_vcan test does this;
# a scenario cannot run tc itself). Every frame on vcan0, both ways, waits
# 2 ms in the qdisc, so the sensor-to-command latency the bench measures from
# socket timestamps cannot be below 4 ms: that is the mechanism asserted (the
# median, so a few frames that beat the qdisc's timer could not hide a bench
# that ignores it). A slower machine only adds latency, so the bound holds
# under any load: answers that come after their period are measured too
# (late_answers), and a controller that answers late is not "silent". Tracking and deadline budgets are not asserted: under
# 4-6 ms of added latency and the emulated VM's jitter the SMC loop has been
# seen both tracking within 2 deg and oscillating at 17 deg in CI,
# the physics of added delay, not the bench.
name: netem_delay_rt
description: realtime loop under netem delay 2 ms on vcan0
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
mode: realtime
silence_limit_periods: 250
duration_s: 5
references:
  roll_deg: [[0, 0], [1, 10], [3, 0]]
checks:
  - {kind: latency_p50, name: the netem delay is seen (median above 4 ms), min: 4000}
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
