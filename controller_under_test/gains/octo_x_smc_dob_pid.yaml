# yaml-language-server: $schema=../../bench/schema/gains.schema.json
# The proposed SMC-DOB/PID cascade for the octocopter X (plant_model/vehicles/octo_x.yaml)
# (docs/controller.md, "Gains for another airframe"): the paper's Table 2
# gains (paper_smc_dob_pid.yaml, read in SI) carried to this airframe.
#  - K1 (a torque) in proportion to each axis's reachable torque at u_max
#    (Mixer::torque_limits): roll x1.9201, pitch x1.6629, yaw x1.3349
#    against the F550's;
#  - K2 so that the observer's bandwidth K2 b = K2 / I stays the paper's:
#    x2.1057 (roll, pitch) and x2.1603 (yaw), the inertia ratios;
#  - the outer PID by eq. (23) (beta 4) on the model the relay test
#    identifies in the loop on this airframe (scenarios/airframes/
#    relay_autotune_octo_x.yaml, then hilbench tune --kp --delay).
controller: smc_dob_pid
description: paper gains carried to the octocopter X (plant_model/vehicles/octo_x.yaml)
gain_units: si
dt_s: 0.008
attitude_ref_limit_rad: 0.2618
rate_ref_limit_radps: 3.0
model:
  Ixx_kgm2: 0.0479
  Iyy_kgm2: 0.0479
  Izz_kgm2: 0.0957
  frame: octo_x
  arm_length_m: 0.35
  yaw_moment_arm_m: 0.01662     # d = k_m / k_f
  thrust_per_esc_N: 10.555       # 2 k_f w0 * 800 rad/s per unit, w0 = 464.6 rad/s
  u_max_N: 3.0
  esc_min: 0.0
  esc_max: 1.0
smc:
  dob_variant: consistent
  roll:  {K1: 0.9601, K2: 0.4211}
  pitch: {K1: 0.8314, K2: 0.4211}
  yaw:   {K1: 3.2572, K2: 1.9874}
outer_pid: {Kc: 14.26, tauI_s: 0.2387, tauD_s: 0.00446, deriv_filter_N: 10}   # eq. (23) on Kp 1.0163, d 0.02601 s
failsafe: {hold_periods: 3, stale_periods: 3}
