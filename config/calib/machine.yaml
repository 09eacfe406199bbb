# A simulated machine as built (docs/calibration.md): config/lindelta.yaml with every joint
# centre (f0_i, b_i) and encoder zero (home_offset) up to ±1 mm off, every rail direction
# up to ±0.5° about two axes across it, every link up to ±0.5 mm: calibrate::as_built,
# seed 8, written by calibrate_make_machine config/lindelta.yaml 8 config/calib/machine.yaml.
# A model names it as sim.plant; the controller never sees it.
robot:
  urdf: machine.urdf
  payload: 0
  singularity:
    min_transmission: 0.2
    min_det_jx: 0.05
controller:
  cycle_rate: 1000
  mode: csp
  gains:
    kp: [2500, 2500, 2500]
    kd: [100, 100, 100]
  following_error:
    window: 0.004
    time: 0.01
limits:
  velocity: 1.0
  acceleration: 30.0
  torque: 1.91
  approach_speed: 0.05
axes:
  - node_id: 1
    pulley_radius: 0.031
    inertia: {rotor: 4.2e-05, coupling: 5e-06, pulley: 0.00012}
    friction: {coulomb: 0, viscous: 0, smoothing: 0.05}
    counts_per_rev: 1048576
    polarity: 1
    home_offset: 0.30053212585879
    rated_torque: 0.64
    max_torque: 1.91
  - node_id: 2
    pulley_radius: 0.031
    inertia: {rotor: 4.2e-05, coupling: 5e-06, pulley: 0.00012}
    friction: {coulomb: 0, viscous: 0, smoothing: 0.05}
    counts_per_rev: 1048576
    polarity: 1
    home_offset: 0.299964248152584
    rated_torque: 0.64
    max_torque: 1.91
  - node_id: 3
    pulley_radius: 0.031
    inertia: {rotor: 4.2e-05, coupling: 5e-06, pulley: 0.00012}
    friction: {coulomb: 0, viscous: 0, smoothing: 0.05}
    counts_per_rev: 1048576
    polarity: 1
    home_offset: 0.300890407830194
    rated_torque: 0.64
    max_torque: 1.91
bus:
  interface: vcan0
  bitrate: 1000000
  sdo_timeout: 0.5
  boot_timeout: 5.0
  heartbeat_period: 0.05
  heartbeat_timeout: 0.15
  pdo_timeout_cycles: 3
drives:
  quick_stop_option: 6
  quick_stop_deceleration: 0
  emcy_stop_register: generic
  emcy_stop_classes: ""
lifecycle:
  feedback_timeout: 0.5
  settle_time: 0.01
  enable_timeout: 2.0
  start_hold: 0.1
  standstill_velocity: 0.002
  standstill_cycles: 20
  standstill_timeout: 1.0
  disable_timeout: 0.5
  final_state: disable_voltage
sim:
  mass_mismatch: 0.0
  friction: false
  friction_coulomb: 0.0
  friction_viscous: 0.0
  torque_noise: 0.0
  substeps: 10
  seed: 1
  drive:
    profile: lenient
