# Stage 2 of the calibration (issue #14): the turbulence intensity, fitted
# to Table 1's proposed MSE (9.17 deg^2) alone, with the calibrated vehicle
# and nothing else changed. sigma on roll and pitch together, 8 turbulence
# and sensor seeds per value; the yaw sigma keeps its ratio (1/8) to them.
# scenarios/paper/predictions.sh reads sweep_summary.json and interpolates.
sweep: table1_turbulence_fit
description: Table 1 proposed MSE against turbulence sigma, calibrated vehicle
scenario: table1_proposed.yaml
parameters:
  - {name: sigma_Nm, set: [scenario:disturbances.0.sigma_Nm, scenario:disturbances.1.sigma_Nm], values: [0.01, 0.02, 0.03, 0.04]}
monte_carlo:
  runs: 8
  first_seed: 1350
  seeds: [scenario:disturbances.0.seed, scenario:disturbances.1.seed, scenario:disturbances.2.seed, scenario:sensors.seed]
