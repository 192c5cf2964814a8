# Used by acceptance.sh node-stop: the external controller is SIGSTOPped for
# 0.5 s mid-run. Short answer timeout and a generous silence limit, so the
# run rides through the stop and counts it.
name: node_stopped
vehicle: ../../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 8
answer_timeout_s: 0.02
silence_limit_periods: 400
references:
  roll_deg: [[0, 0], [1, 5], [6, 0]]
checks:
  - {kind: consecutive_lost, name: the stop is seen as lost steps, max: 0, expect: fail}
  # While no answer comes, the plant holds the last command (answer_timeout_s,
  # then zero-order hold), and the SMC's commands chatter (0.28-0.86): holding
  # one extreme for 0.2-0.3 s swings roll by 15-90 deg, depending on which
  # command was last and on when the signal landed, which lockstep cannot
  # make repeatable, so it is not bounded here (signals.csv has it). What is
  # asserted: the outage was seen, and the loop recovered afterwards.
  - {kind: max_abs_error, name: recovered (roll within 2 deg of its reference), axis: roll, max: 2, window_s: [7, 8]}
