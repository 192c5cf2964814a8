# Used by acceptance.sh node-restart: the external controller is SIGKILLed
# mid-run and a new one started on the same interface. Short answer timeout
# and a generous silence limit, so the run rides through the restart.
name: node_restarted
vehicle: ../../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../../controller_under_test/gains/paper_smc_dob_pid.yaml}
duration_s: 12
# A restarted node has not seen the step its predecessor was answering, so a
# waiting lockstep would wait for ever: this test models the lossy link
# (on_missing_answer: hold) and asserts detection and recovery. A restart
# that leaves the run identical needs the bench to replay the history to the
# new node (open: docs/reliability.md).
on_missing_answer: hold
answer_timeout_s: 0.02
silence_limit_periods: 1500
references:
  roll_deg: [[0, 0], [1, 5], [10, 0]]
checks:
  - {kind: consecutive_lost, name: the restart is seen as lost steps, max: 0, expect: fail}
  # While no answer comes, the plant holds the last command (answer_timeout_s,
  # then zero-order hold), and the SMC's commands chatter (0.28-0.86): holding
  # one extreme for 0.2-0.3 s swings roll by 15-90 deg, depending on which
  # command was last and on when the signal landed, which lockstep cannot
  # make repeatable, so it is not bounded here (signals.csv has it). What is
  # asserted: the outage was seen, and the loop recovered afterwards.
  - {kind: max_abs_error, name: recovered (roll within 2 deg of its reference), axis: roll, max: 2, window_s: [11, 12]}
