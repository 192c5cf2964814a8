# yaml-language-server: $schema=../../bench/schema/gains.schema.json
# The proposed SMC-DOB/PID cascade for the PX4 Gazebo iris (quad X)
# (docs/controller.md, "Gains for another airframe"): the paper's Table 2
# gains (paper_smc_dob_pid.yaml, read in SI) carried to this airframe.
#  - K1 (a torque) in proportion to each axis's reachable torque at u_max
#    (Mixer::torque_limits): roll x0.8818, pitch x0.4727, yaw x2.4096
#    against the F550's;
#  - K2 so that the observer's bandwidth K2 b = K2 / I stays the paper's:
#    x1.2830 (roll, pitch) and x1.2466 (yaw), the inertia ratios;
#  - the outer PID by eq. (23) (beta 4) on the model the relay test
#    identifies in the loop on this airframe (scenarios/airframes/
#    relay_autotune_iris.yaml, then hilbench tune --kp --delay).
controller: smc_dob_pid
description: paper gains carried to the PX4 Gazebo iris (quad X)
gain_units: si
dt_s: 0.008
attitude_ref_limit_rad: 0.2618
rate_ref_limit_radps: 3.0
model:
  Ixx_kgm2: 0.029125
  Iyy_kgm2: 0.029125
  Izz_kgm2: 0.055225
  rotors:                       # the iris's, FRD (plant_model/vehicles/iris.yaml)
    - {position_B_m: [0.13, 0.22, -0.023], spin: ccw}
    - {position_B_m: [-0.13, -0.20, -0.023], spin: ccw}
    - {position_B_m: [0.13, -0.22, -0.023], spin: cw}
    - {position_B_m: [-0.13, 0.20, -0.023], spin: cw}
  yaw_moment_arm_m: 0.06        # momentConstant
  thrust_per_esc_N: 10.347       # 2 k_f w0 * 1100 rad/s per unit, w0 = 805.4 rad/s
  u_max_N: 3.0
  esc_min: 0.0
  esc_max: 1.0
smc:
  dob_variant: consistent
  roll:  {K1: 0.4409, K2: 0.2566}
  pitch: {K1: 0.2364, K2: 0.2566}
  yaw:   {K1: 5.8795, K2: 1.1469}
outer_pid: {Kc: 10.17, tauI_s: 0.3541, tauD_s: 0.00661, deriv_filter_N: 10}   # eq. (23) on Kp 0.9607, d 0.03858 s
failsafe: {hold_periods: 3, stale_periods: 3}
