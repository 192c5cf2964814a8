# A sweep whose target key does not exist in the gains file: refused with
# file:line:column before any run starts.
sweep: bad_target
scenario: ../../../scenarios/paper/attitude_steps.yaml
parameters:
  - {name: K3, set: [gains:smc.roll.K3], values: [1, 2]}
