# yaml-language-server: $schema=../../bench/schema/vehicle.schema.json
# F550-class hexacopter (DJI Flame Wheel F550 frame, 2212/920KV motors,
# 10x3.8 in propellers, 3S-4S battery): the size class of the reference paper.
# Units are in the key names. Derivations and sources: docs/plant_model.md.
name: F550-class hexacopter
source: >-
  Frame geometry and take-off mass range from the DJI F550 specification
  (550 mm diagonal wheelbase, 1.2-2.4 kg take-off). Inertia computed from a
  component mass budget; rotor coefficients from static propeller
  coefficients C_T = 0.11, C_P = 0.045 typical of 10 in props.
mass_kg: 1.8                         # mid-range take-off mass
arm_length_m: 0.275                  # half the 550 mm wheelbase
Ixx_kgm2: 0.0227                     # component budget, docs/plant_model.md
Iyy_kgm2: 0.0227
Izz_kgm2: 0.0443
Ixy_kgm2: 0.0
Ixz_kgm2: 0.0
Iyz_kgm2: 0.0
thrust_coeff_N_per_radps2: 1.42e-5   # C_T rho D^4 / (2 pi)^2, D = 0.254 m
torque_coeff_Nm_per_radps2: 2.36e-7  # C_P/(2 pi) rho D^5 / (2 pi)^2
motor_time_constant_s: 0.04          # 2212-class outrunner with 10 in prop
esc_cmd_min: 0.0                     # ESC units: throttle fraction
esc_cmd_max: 1.0
esc_slew_per_s: 0.0                  # no slew limit
rotor_speed_per_cmd_radps: 800.0     # full throttle ~7600 rpm loaded on 3S
rotor_speed_limit_radps: 820.0
gravity_mps2: 9.80665
