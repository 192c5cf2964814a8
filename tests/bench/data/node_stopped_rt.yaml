# Used by acceptance.sh realtime-stop: in real time the external controller
# is SIGSTOPped for 0.5 s. Periods keep their wall-clock deadlines, so about
# 62 periods (0.5 s / 8 ms) go unanswered; the test asserts that the bench
# counts them (a lower bound: a loaded machine only stretches the stop).
# Five seconds of silence end the run. The stop is meant to be 0.5 s, but
# on a loaded machine the test's SIGCONT can come late (with one core under
# stress-ng beside the VM: no answer for 2 s, when the limit was 250
# periods), and the run must still finish and count what went missing.
name: node_stopped_rt
vehicle: ../../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../../controller_under_test/gains/paper_smc_dob_pid.yaml}
mode: realtime
silence_limit_periods: 625
duration_s: 8
references:
  roll_deg: [[0, 0], [1, 5], [4, 0]]
checks:
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
