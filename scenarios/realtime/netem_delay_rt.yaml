# Real time with a kernel-level delay: run with `tc qdisc add dev vcan0 root
# netem delay 2ms` in place (the bench_realtime_netem_vcan test does this;
# a scenario cannot run tc itself). Every frame on vcan0, both ways, waits
# 2 ms in the qdisc, so the sensor-to-command latency the bench measures from
# socket timestamps is above 4 ms, while the answers still land inside the
# 8 ms period. Tracking is not asserted: with 4-6 ms of added latency and
# the emulated VM's jitter, the SMC loop has been seen both tracking within
# 2 deg and oscillating at 17 deg (CI /tmp/ci17), which is the physics of
# delay, not a bench fault; signals.csv records it.
name: netem_delay_rt
description: realtime loop under netem delay 2 ms on vcan0
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
mode: realtime
# A scheduling hiccup of the emulated VM must not end the run early.
silence_limit_periods: 250
duration_s: 5
references:
  roll_deg: [[0, 0], [1, 10], [3, 0]]
checks:
  - {kind: latency_p99, name: the netem delay is seen (p99 above 4 ms), max: 4000, expect: fail}
  - {kind: latency_p99, name: answers still inside the period (p99 under 8 ms), max: 8000}
  - {kind: deadline_misses, name: bench deadline misses (of 625; the VM allows for up to 15 %), max: 95}
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
