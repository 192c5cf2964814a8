# yaml-language-server: $schema=../../bench/schema/scenario.schema.json
# Paper section 4.2, Fig. 6: the outer-loop relay test on roll. The node runs
# its relay autotuner (Kt = 1, relay +-30 deg, hysteresis 15 deg) over the
# normal SMC-DOB inner loop, identifies G(s) = Kp e^(-ds)/s from the
# sustained oscillation (eqs. 19-22) and reports it in CTRL_AUTOTUNE. The
# bench writes autotune.json with the model and the eq. (23) gains (beta 4).
name: relay_autotune
description: outer-loop relay test, Fig. 6
vehicle: ../../plant_model/vehicles/f550.yaml
controller: {kind: smc_dob_pid, gains: ../../controller_under_test/gains/paper_smc_dob_pid.yaml}
control: relay_autotune
autotune: {beta: 4}
duration_s: 30
checks:
  - {kind: autotune_completed, name: the relay identification finishes within 25 s, max: 25}
  - {kind: motor_limit, name: motor commands within ESC range, max: 1.0}
  - {kind: deadline_misses, name: every step answered, max: 0}
