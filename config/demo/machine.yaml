# The simulated machine of the identification demo (docs/identification.md): the
# reference robot with masses off by up to ±20 %, other rotor inertias and belt
# friction. model.yaml names it as its sim.plant; the controller never sees it.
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
limits:
  position: [0.30, 0.90]
  velocity: 1.0
  acceleration: 30.0
  torque: 1.91
  approach_speed: 0.05
axes:
  - node_id: 1
    pulley_radius: 0.031
    inertia: {rotor: 4.83e-05, coupling: 5.75e-06, pulley: 0.000138}
    friction: {coulomb: 0.03, viscous: 0.0002, smoothing: 0.05}
    counts_per_rev: 1048576
    polarity: 1
    home_offset: 0.30
    rated_torque: 0.64
    max_torque: 1.91
  - node_id: 2
    pulley_radius: 0.031
    inertia: {rotor: 3.78e-05, coupling: 4.5e-06, pulley: 0.000108}
    friction: {coulomb: 0.04, viscous: 0.0003, smoothing: 0.05}
    counts_per_rev: 1048576
    polarity: 1
    home_offset: 0.30
    rated_torque: 0.64
    max_torque: 1.91
  - node_id: 3
    pulley_radius: 0.031
    inertia: {rotor: 4.41e-05, coupling: 5.25e-06, pulley: 0.000126}
    friction: {coulomb: 0.05, viscous: 0.0004, smoothing: 0.05}
    counts_per_rev: 1048576
    polarity: 1
    home_offset: 0.30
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
sim:
  mass_mismatch: 0.0
  friction: false
  friction_coulomb: 0.0
  friction_viscous: 0.0
  torque_noise: 0.0
  substeps: 10
  seed: 1
