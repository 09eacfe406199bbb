# lindelta controller configuration: what the URDF has no place for.
# SI units throughout (m, kg, s, rad, N, N·m). Every key is checked: an unknown
# or misspelt key is an error, as is a value outside its physical range.
# Read by lindelta::load_setup(); programs default to config/lindelta.yaml.

robot:
  urdf: lindelta.urdf        # geometry and masses; relative to this file's folder
  payload: 0.0               # [kg] carried at the platform centre P
  singularity:               # below these the robot is treated as singular
    min_transmission: 0.2    # min_i e_i·s_i (dead point as it reaches 0)
    min_det_jx: 0.05         # |det J_x| (links coplanar as it reaches 0)

controller:
  cycle_rate: 1000           # [Hz] SYNC and control-loop rate
  mode: csp                  # csp: cyclic synchronous position | cst: cyclic synchronous torque
  gains:                     # computed torque: d̈_ref + kd ė + kp e; one number or one per axis
    kp: [2500, 2500, 2500]   # [1/s²]
    kd: [100, 100, 100]      # [1/s]  (kd² = 4 kp: critically damped)
  following_error:           # CST: |d_ref − d| beyond the window for longer than the time stops the run
    window: 0.004            # [m]  (CSP: the drive's own following error, 0x6065 / 0x6066, applies)
    time: 0.01               # [s]
  # overspeed: 1.25          # [m/s] a measured slider speed above this stops the motion, CSP and CST
                             #     (default 1.25 × limits.velocity)

limits:
  position: [0.30, 0.90]     # [m] slider travel used by the controller (optional;
                             #     within each rail's URDF <limit>, which is the default)
  velocity: 1.0              # [m/s] per slider; at most the URDF rails' <limit velocity>
  acceleration: 30.0         # [m/s²] per slider
  torque: 1.91               # [N·m] per motor for any commanded path; at most each axis' max_torque
  approach_speed: 0.05       # [m/s] platform speed of the move to a path's start

# One entry per rail, in order: axes[0] drives rail_1, axes[1] rail_2, axes[2] rail_3.
# theta = d / pulley_radius; J_m = rotor + coupling + pulley (about the motor axis).
# friction (optional, off when absent or zero), in torque units:
#   tau_f = coulomb·tanh(theta_dot / smoothing) + viscous·theta_dot
axes:
  - node_id: 1               # CANopen node id, 1..127
    pulley_radius: 0.031     # [m] belt pulley pitch radius
    inertia: {rotor: 0.42e-4, coupling: 0.05e-4, pulley: 1.20e-4}   # [kg·m²]
    friction: {coulomb: 0.0, viscous: 0.0, smoothing: 0.05}         # [N·m], [N·m·s/rad], [rad/s]
    counts_per_rev: 1048576  # encoder counts per motor revolution (20-bit)
    polarity: 1              # 1: +counts moves the slider along +s_i; -1: reversed
    home_offset: 0.30        # [m] slider position d at encoder count 0
    rated_torque: 0.64       # [N·m] the drive's 0x6076 (200 W servo)
    max_torque: 1.91         # [N·m] peak; commanded torque is clamped to it
  - node_id: 2
    pulley_radius: 0.031
    inertia: {rotor: 0.42e-4, coupling: 0.05e-4, pulley: 1.20e-4}
    friction: {coulomb: 0.0, viscous: 0.0, smoothing: 0.05}
    counts_per_rev: 1048576
    polarity: 1
    home_offset: 0.30
    rated_torque: 0.64
    max_torque: 1.91
  - node_id: 3
    pulley_radius: 0.031
    inertia: {rotor: 0.42e-4, coupling: 0.05e-4, pulley: 1.20e-4}
    friction: {coulomb: 0.0, viscous: 0.0, smoothing: 0.05}
    counts_per_rev: 1048576
    polarity: 1
    home_offset: 0.30
    rated_torque: 0.64
    max_torque: 1.91

bus:
  interface: vcan0           # SocketCAN interface (for --bus other than sim)
  bitrate: 1000000           # [bit/s] a CiA 301 rate, for the bus budget
  sdo_timeout: 0.5           # [s] per SDO request
  boot_timeout: 5.0          # [s] waiting for boot-up after an NMT reset
  heartbeat_period: 0.05     # [s] producer time written to each drive's 0x1017 (whole ms)
  heartbeat_timeout: 0.15    # [s] master's consumer time per node (> heartbeat_period)
  pdo_timeout_cycles: 3      # SYNC cycles without a drive's TPDO before the run stops (optional)

# What every drive is asked at bring-up, and which of its EMCYs stop a run.
# Optional; absent keys keep these defaults.
drives:
  quick_stop_option: 6       # 0x605A, written and read back: 6 = stop on the quick stop ramp and stay in
                             # Quick stop active (the run switches the power off once it has seen
                             # standstill); 2 = stop, then Switch on disabled on its own; 0 = coast
  quick_stop_deceleration: 0 # [m/s²] of a slider, written to 0x6085 in counts/s²; 0: the drive's own
  emcy_stop_register: generic  # an EMCY whose error register has one of these bits stops the run
                             # (generic current voltage temperature communication device_profile manufacturer)
  emcy_stop_classes: ""      # ... or whose error code is of one of these classes (current voltage temperature
                             # device_hardware device_software additional_modules monitoring communication
                             # protocol external additional_functions device_specific unknown);
                             # any other EMCY is a warning, listed in the report; a drive in Fault always stops it

# The run's lifecycle (optional; these are the defaults): configured → ready →
# enabling → moving → stopping → disabling → released. Every step has a timeout.
# A stop (a fault, a signal, or the end of the motion) holds every drive in
# Quick stop (or at its final pose) until it is at standstill: its speed below
# standstill_velocity for standstill_cycles consecutive cycles, in a state that
# produces no motion; then the power goes off (final_state).
lifecycle:
  feedback_timeout: 0.5      # [s] first TPDO from every drive once operational
  settle_time: 0.01          # [s] of fresh TPDOs before the start position is taken
  enable_timeout: 2.0        # [s] every drive in Operation enabled
  start_hold: 0.1            # [s] hold the start pose, enabled, before the motion
  standstill_velocity: 0.002 # [m/s] slider speed estimate counted as at rest ...
  standstill_cycles: 20      # ... for this many consecutive cycles
  standstill_timeout: 1.0    # [s] stop command to standstill; then power off anyway (reported)
  disable_timeout: 0.5       # [s] standstill to the final state
  final_state: disable_voltage  # disable_voltage: Switch on disabled | shutdown: Ready to switch on

# The simulated robot (--bus sim): how the "measured" plant differs from the model.
# Optional; absent keys keep these defaults.
sim:
  engine: lindelta           # who integrates the simulated robot: lindelta (the model's own forward
                             # dynamics) | pinocchio (Pinocchio's constrained dynamics of the URDF's tree
                             # with its three loop closures: a machine that is not the model's code)
  mass_mismatch: 0.0         # relative error of the plant's masses (0.05 = +5 %), > -1
  friction: false            # plant has friction even when the model has none
  friction_coulomb: 0.0      # [N·m] plant friction when friction is true
  friction_viscous: 0.0      # [N·m·s/rad]
  torque_noise: 0.0          # [N·m] standard deviation of the measured torque
  substeps: 10               # plant integration steps per control cycle, 1..1000
  seed: 1                    # noise seed
  # plant: machine.yaml      # optional: another setup (its own YAML + URDF, relative to this
  #                          # file's folder) for the machine the simulated drives move, while
  #                          # the controller uses this one; the keys above apply on top. Its
  #                          # robot.payload is carried unless the trajectory names a payload.
  # tracker:                 # optional: a simulated measuring device (a laser tracker) watching the
  #                          # platform centre; run --trajectory calibration writes its OUT/meas.csv
  #   noise: 1.0e-5          # [m] standard deviation of each coordinate of a measurement, 0..0.1
  #   settle: 0.2            # [s] the platform still this long before each measurement
  #   frame: {xyz: [1.5, -0.8, 0.35], rpy: [0, 0, 2.4]}  # its frame in the machine's base frame [m, rad]
  #                          # (URDF's rpy); absent: the base frame itself (docs/calibration.md)
  # How the simulated drives behave (--bus sim and lindelta_simdrives), described
  # in docs/simulated-drives.md. Optional; absent, all three are `lenient`.
  drive:
    profile: lenient         # strict: a commercial servo's rules and timing (boot 1 s, SDO answers
                             #   after 5 ms, 0x6061 20 ms after 0x6060 and no mode switch while
                             #   enabled, following error fault, SYNC loss and 0x60C2/SYNC mismatch
                             #   faults, pre-operational on a heartbeat event, brake closing in
                             #   50 ms); lenient: instant, none of the timing-dependent rules
    # Any field below overrides the profile for all three drives:
    # boot_time: 1.0               # [s] power-on / NMT reset to boot-up
    # sdo_latency: 0.005           # [s] before every SDO answer
    # mode_switch_latency: 0.02    # [s] until 0x6061 shows a new 0x6060
    # refuse_mode_switch_enabled: true  # 0x6060 writes in Operation enabled abort 0x08000022
    # following_error_window: 20000     # [counts] 0x6065: statusword bit 13 beyond it
    # following_error_time: 10     # [ms] 0x6066: beyond the window this long ...
    # following_error_fault: true  # ... is a fault with EMCY 0x8611
    # error_behaviour: 0           # 0x1029:1 on heartbeat / SYNC loss: 0 pre-operational, 1 no change, 2 stopped
    # abort_connection: 1          # 0x6007: 0 nothing, 1 fault, 2 disable voltage, 3 quick stop
    # sync_loss: true              # no SYNC for 3 periods while operational: EMCY 0x8700, 0x6007
    # leave_operational: true      # leaving Operational while driving the motor: EMCY 0x8100, 0x6007
    # sync_mismatch_fault: true    # SYNC period off 0x60C2 by > 10 %, 5 in a row: fault, EMCY 0x6320
    # quick_stop_option: 2         # 0x605A: 0 coast; 1-4 stop, then switch on disabled; 5-8 stop and stay
    # halt_option: 1               # 0x605D: 1 slow-down ramp, 2 quick-stop ramp, 3-4 torque limit
    # fault_reaction_option: 2     # 0x605E: 0 coast, 1 slow-down ramp, 2 quick-stop ramp, 3-4 torque limit
    # quick_stop_deceleration: 10000  # [rad/s²] at the motor, 0x6085 (stored in counts/s²)
    # profile_deceleration: 5000   # [rad/s²] 0x6084, the slow-down ramp
    # standstill_velocity: 0.01    # [rad/s] a stop is complete below this ...
    # standstill_time: 0.01        # [s] ... for this long
    # holding_brake: true          # the motor has a holding brake
    # brake_engage_delay: 0.05     # [s] from the command until the brake holds
    # axes:                        # optional: one map per axis, in the order of axes:, each with
    #   - {}                       #   its own profile: and fields, over the ones above
    #   - {sdo_latency: 0.02}
    #   - {profile: strict}
