# yaml-language-server: $schema=../../../bench/schema/vehicle.schema.json
# Thirteen rotors: the airframe takes 4 to 12 (the firmware's fixed capacity).
name: thirteen rotors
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
  - {position_B_m: [0.4000, 0.0000, 0], spin: ccw}
  - {position_B_m: [0.3542, 0.1859, 0], spin: cw}
  - {position_B_m: [0.2272, 0.3292, 0], spin: ccw}
  - {position_B_m: [0.0482, 0.3971, 0], spin: cw}
  - {position_B_m: [-0.1418, 0.3740, 0], spin: ccw}
  - {position_B_m: [-0.2994, 0.2652, 0], spin: cw}
  - {position_B_m: [-0.3884, 0.0957, 0], spin: ccw}
  - {position_B_m: [-0.3884, -0.0957, 0], spin: cw}
  - {position_B_m: [-0.2994, -0.2652, 0], spin: ccw}
  - {position_B_m: [-0.1418, -0.3740, 0], spin: cw}
  - {position_B_m: [0.0482, -0.3971, 0], spin: ccw}
  - {position_B_m: [0.2272, -0.3292, 0], spin: cw}
  - {position_B_m: [0.3542, -0.1859, 0], spin: ccw}
