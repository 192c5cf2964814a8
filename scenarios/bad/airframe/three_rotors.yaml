# yaml-language-server: $schema=../../../bench/schema/vehicle.schema.json
# Three rotors: the airframe takes 4 to 12.
name: three rotors
mass_kg: 1.545
Ixx_kgm2: 0.029125
Iyy_kgm2: 0.029125
Izz_kgm2: 0.055225
thrust_coeff_N_per_radps2: 5.84e-6
torque_coeff_Nm_per_radps2: 3.504e-7
motor_time_constant_s: 0.0125
rotor_speed_per_cmd_radps: 1100.0
rotor_speed_limit_radps: 1100.0
rotors:
  - {position_B_m: [0.2, 0, 0], spin: ccw}
  - {position_B_m: [-0.1, 0.17, 0], spin: cw}
  - {position_B_m: [-0.1, -0.17, 0], spin: ccw}
