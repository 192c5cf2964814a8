# yaml-language-server: $schema=../../bench/schema/vehicle.schema.json
# A coaxial X8: the F550-class propulsion (f550.yaml) as four coaxial pairs
# on a quad X frame of the F550's arm length. The rotors of octo_coax_x8
# (common/airframe.hpp), written out because the lower ones differ.
name: coaxial X8 (F550-class propulsion)
source:
  taken: >-
    rotor coefficients, motor lag and ESC range of f550.yaml (its sources:
    docs/plant_model.md).
  assumed: >-
    arm length 0.275 m (the F550's); 0.08 m between the upper and the lower
    propeller of a pair (about 0.3 propeller diameters, a common coaxial
    spacing); the lower rotors work in the upper rotors' wake and give 20 %
    less thrust and drag torque at the same speed (the usual figure for a
    coaxial pair's loss against two isolated rotors; the bench models it as
    a smaller k_f and k_m on rotors 5-8); take-off mass 2.4 kg; inertia
    scaled from the F550's by the rotor count (Izz = 0.0443 * 8/6), with
    Ixx = Iyy = Izz/2, rounded up.
mass_kg: 2.4
Ixx_kgm2: 0.0296
Iyy_kgm2: 0.0296
Izz_kgm2: 0.0591
thrust_coeff_N_per_radps2: 1.42e-5
torque_coeff_Nm_per_radps2: 2.36e-7
motor_time_constant_s: 0.04
rotor_speed_per_cmd_radps: 800.0
rotor_speed_limit_radps: 820.0
# octo_coax_x8's rotors at 0.275 m (0.275/sqrt(2) = 0.194454 m along x and
# y), 0.04 m above and below the arm; the lower ones with 0.8 k_f and k_m.
rotors:
  - {position_B_m: [0.194454, 0.194454, -0.04], spin: ccw}    # 1 front right, upper
  - {position_B_m: [-0.194454, -0.194454, -0.04], spin: ccw}  # 2 rear left, upper
  - {position_B_m: [0.194454, -0.194454, -0.04], spin: cw}    # 3 front left, upper
  - {position_B_m: [-0.194454, 0.194454, -0.04], spin: cw}    # 4 rear right, upper
  - {position_B_m: [0.194454, 0.194454, 0.04], spin: cw, thrust_coeff_N_per_radps2: 1.136e-5, torque_coeff_Nm_per_radps2: 1.888e-7}
  - {position_B_m: [-0.194454, -0.194454, 0.04], spin: cw, thrust_coeff_N_per_radps2: 1.136e-5, torque_coeff_Nm_per_radps2: 1.888e-7}
  - {position_B_m: [0.194454, -0.194454, 0.04], spin: ccw, thrust_coeff_N_per_radps2: 1.136e-5, torque_coeff_Nm_per_radps2: 1.888e-7}
  - {position_B_m: [-0.194454, 0.194454, 0.04], spin: ccw, thrust_coeff_N_per_radps2: 1.136e-5, torque_coeff_Nm_per_radps2: 1.888e-7}
