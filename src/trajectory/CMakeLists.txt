find_package(fmt REQUIRED)
lindelta_add_layer(trajectory
  SOURCES paper_trajectory.cpp fourier_trajectory.cpp torque_sample.cpp plan.cpp payload.cpp motion.cpp
          path.cpp speed_profile.cpp time_scaled_path.cpp time_optimal.cpp jerk_limited.cpp moves.cpp
          motion_summary.cpp kinematic_limits.cpp limits.cpp limit_check.cpp repeated_cycle.cpp
  DEPS lindelta::model lindelta::io
  PRIVATE_DEPS fmt::fmt ruckig::ruckig
  PACKAGES fmt ruckig)
