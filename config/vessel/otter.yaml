# Otter USV (Maritime Robotics, 2.0 m catamaran), 3-DOF hull model parameters.
# Read by tandem::core::load_otter_params (shared/core/otter_model.hpp).
#
# Origin: Fossen's first-principles Otter model, Marine Systems Simulator
# VESSELS/models/otter.m and PythonVehicleSimulator vehicles/otter.py (2024),
# at payload mp = 25 kg. Each value and its source: docs/hull_model.md, the
# "reference" of the comments below ("derived" = computed from those models'
# formulas).
# Every key is optional (absent = the built-in default); unknown keys are errors.

mass:
  # 3x3 mass matrix M = M_RB + M_A about the CO, rows/cols (u, v, r), row-major.
  # Units [kg, kg, kg m; kg, kg, kg m; kg m, kg m, kg m^2]. Derived (reference
  # "3-DOF matrices at mp = 25 kg"). Must be symmetric positive definite.
  matrix: [85.5,   0.0,   0.0,
            0.0, 162.5,  12.25,
            0.0,  12.25, 42.651]
  total_kg: 80.0          # kg, hull 55 + payload 25 (otter.py m + mp)
  x_g_m: 0.1531           # m, CG ahead of the CO, (55*0.2 + 25*0.05)/80 (otter.py rg)
  added_x_udot_kg: 5.5    # kg, |X_udot| = 0.1 * 55 (otter.py), used in C_A
  added_y_vdot_kg: 82.5   # kg, |Y_vdot| = 1.5 * 55 (otter.py), used in C_A

damping:
  # Linear damping D = diag(d_u, d_v, d_r) [N s/m, N s/m, N m s]. Derived:
  # d_u = 24.4 g / U_max (U_max = 3.086 m/s), d_v = M22 / T_sway, d_r = M33 / T_yaw,
  # T_sway = T_yaw = 1 s (otter.py).
  linear: [77.554, 162.5, 42.651]
  yaw_quadratic_nms2: 426.5     # N m s^2, N += -k |r| r, k = 10 * d_r (otter.py)
  crossflow:
    # strip:     otter.py crossFlowDrag(), strip theory: stations x_i = -L/2 + i L/n,
    #            i = 0..n, each Y_i = -(c_v/(n+1)) |v_r + x_i r| (v_r + x_i r),
    #            N_i = x_i Y_i. Reproduces the reference's steady-turn table.
    # separable: the reference's approximation Y = -c_v |v_r| v_r, N = -c_r |r| r
    #            (no v-r coupling; steady turns come out 5-12 % tighter).
    model: strip
    sway_ns2pm2: 211.0    # N s^2/m^2, c_v, Y = -c_v |v_r| v_r at r = 0 (reference), both models
    yaw_nms2: 60.8        # N m s^2, c_r (reference); separable only (strip gives 60.79 itself)
    length_m: 2.0         # m, hull length L (reference); strip only
    intervals: 20         # n, number of strips (otter.py crossFlowDrag n = 20); strip only

propellers:
  # Thrust per propeller T = k n|n| (n in rad/s), forward / reverse (otter.py).
  k_pos_n_per_radps2: 0.01108   # N/(rad/s)^2
  k_neg_n_per_radps2: 0.006445  # N/(rad/s)^2
  # Propeller speed limits, derived: n_max = sqrt(0.5*24.4*g/k_pos) -> +119.7 N,
  # n_min = -sqrt(0.5*13.6*g/k_neg) -> -66.7 N (otter.py; reference -101.7..+103.9).
  n_min_radps: -101.74          # rad/s
  n_max_radps: 103.93           # rad/s
  lever_arm_m: 0.395            # m, y_pont, centre line to pontoon (each propeller)
  time_constant_s: 0.1          # s, first-order propeller speed lag T_n (not a hull state)
