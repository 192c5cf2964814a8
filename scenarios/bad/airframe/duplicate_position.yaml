# yaml-language-server: $schema=../../../bench/schema/vehicle.schema.json
# Rotor 3 at rotor 1's position: refused at rotor 3.
name: duplicate rotor position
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
  - {position_B_m: [0.13, 0.22, 0], spin: ccw}
  - {position_B_m: [-0.13, -0.20, 0], spin: ccw}
  - {position_B_m: [0.13, 0.22, 0], spin: cw}
  - {position_B_m: [-0.13, 0.20, 0], spin: cw}
