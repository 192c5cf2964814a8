# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# A burst of 50 consecutive controller frames lost at t = 2 s (about 13
# periods of 4 frames): the plant holds the last commands, the bench counts
# the run of unanswered steps, and the loop recovers.
name: fault_drop_burst_50
expect: pass
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 4
references:
  roll_deg: [[0, 0], [1, 5], [3, 0]]
can_faults:
  - {kind: drop, start_s: 2, end_s: 4, burst_frames: 50, direction: to_bench}
checks:
  - {kind: consecutive_lost, name: the burst is one run of lost steps (at most 14), max: 14}
  - {kind: consecutive_lost, name: the burst was injected (more than 11), max: 11, expect: fail}
  - {kind: max_abs_error, name: still tracks, axis: roll, max: 10}
