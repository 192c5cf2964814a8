# Four Monte Carlo runs of the strong-gust scenario, for the sweep test over
# vcan0 and vcan1 (one worker on each).
sweep: two_interfaces
scenario: ../../../scenarios/gusts/dryden_strong.yaml
monte_carlo:
  runs: 4
  first_seed: 9100
  seeds: [scenario:disturbances.0.seed, scenario:disturbances.1.seed]
