# A moves file for lindelta_ctrl plan/run --moves (format: docs/motion.md).
# Picks from a fixed point and places on a row of three tray positions, with
# the corners above each point rounded off; SI units, base frame (z up, so the
# work plane z = -0.98 m lies below the static platform).
payload: 0.1                 # [kg] carried at the platform centre
profile: time-optimal        # or jerk-limited
limits:                      # optional; each at most the config's
  acceleration: 25           # [m/s²] per slider
start: [-0.15, 0.0, -0.98]   # where `plan` begins; `run` starts from where the robot stands
moves:
  - {to: [-0.15, 0.0, -0.955], blend: 0.0125}   # up 25 mm, round the corner
  - {to: [0.15, -0.05, -0.955], blend: 0.0125}  # across to above the first place
  - {to: [0.15, -0.05, -0.98], dwell: 0.05}     # down, release
  - {to: [0.15, -0.05, -0.955], blend: 0.0125}
  - {to: [-0.15, 0.0, -0.955], blend: 0.0125}
  - {to: [-0.15, 0.0, -0.98], dwell: 0.05}      # pick the next one
  - {to: [-0.15, 0.0, -0.955], blend: 0.0125}
  - {to: [0.15, 0.0, -0.955], blend: 0.0125}
  - {to: [0.15, 0.0, -0.98], dwell: 0.05}
  - {to: [0.15, 0.0, -0.955], blend: 0.0125}
  - {to: [-0.15, 0.0, -0.955], blend: 0.0125}
  - {to: [-0.15, 0.0, -0.98], dwell: 0.05}
  - {to: [-0.15, 0.0, -0.955], blend: 0.0125}
  - {to: [0.15, 0.05, -0.955], blend: 0.0125}
  - {to: [0.15, 0.05, -0.98], dwell: 0.05}
  - {to: [0.15, 0.05, -0.955], blend: 0.0125}
  - {to: [-0.15, 0.0, -0.955], blend: 0.0125}
  - to: [-0.15, 0.0, -0.98]
