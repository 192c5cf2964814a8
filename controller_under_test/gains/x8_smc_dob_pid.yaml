# yaml-language-server: $schema=../../bench/schema/gains.schema.json
# The proposed SMC-DOB/PID cascade for the coaxial X8 (plant_model/vehicles/x8.yaml)
# (docs/controller.md, "Gains for another airframe"): the paper's Table 2
# gains (paper_smc_dob_pid.yaml, read in SI) carried to this airframe.
#  - K1 (a torque) in proportion to each axis's reachable torque at u_max
#    (Mixer::torque_limits): roll x1.6330, pitch x1.4142, yaw x1.3349
#    against the F550's;
#  - K2 so that the observer's bandwidth K2 b = K2 / I stays the paper's:
#    x1.2996 (roll, pitch) and x1.3341 (yaw), the inertia ratios;
#  - the outer PID by eq. (23) (beta 4) on the model the relay test
#    identifies in the loop on this airframe (scenarios/airframes/
#    relay_autotune_x8.yaml, then hilbench tune --kp --delay).
controller: smc_dob_pid
description: paper gains carried to the coaxial X8 (plant_model/vehicles/x8.yaml)
gain_units: si
dt_s: 0.008
attitude_ref_limit_rad: 0.2618
rate_ref_limit_radps: 3.0
model:
  Ixx_kgm2: 0.0296
  Iyy_kgm2: 0.0296
  Izz_kgm2: 0.0591
  frame: octo_coax_x8
  arm_length_m: 0.275
  yaw_moment_arm_m: 0.01662     # d = k_m / k_f, upper and lower rotors alike
  thrust_per_esc_N: 9.796        # the mean of the upper (10.34) and lower (9.25) rotors' 2 k_f w0 * 800
  u_max_N: 3.0
  esc_min: 0.0
  esc_max: 1.0
smc:
  dob_variant: consistent
  roll:  {K1: 0.8165, K2: 0.2599}
  pitch: {K1: 0.7071, K2: 0.2599}
  yaw:   {K1: 3.2572, K2: 1.2274}
outer_pid: {Kc: 10.01, tauI_s: 0.3474, tauD_s: 0.00648, deriv_filter_N: 10}   # eq. (23) on Kp 0.9945, d 0.03785 s
failsafe: {hold_periods: 3, stale_periods: 3}
