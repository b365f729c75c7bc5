# ROSCO toolbox tuning input (the toolbox's own schema, rosco/toolbox/inputs/toolbox_schema.yaml)
# for the Rotor <-> Gearbox <-> Generator turbine. controller/tune.py reads it, fills the
# turbine's rotor radius, inertia, gear ratio and Cp/Ct/Cq surfaces from the repository's models,
# tunes and writes controller/DISCON.IN.
path_params:
  FAST_InputFile: none            # no OpenFAST model: the Turbine is filled by tune.py
  FAST_directory: .
  rotor_performance_filename: Cp_Ct_Cq.txt

turbine_params:
  rotor_inertia: 0.0              # replaced by tune.py: rigid drive train referred to the rotor shaft
  rated_rotor_speed: 1.95150      # rad/s: 1800 rpm generator / N = 96.59
  v_min: 3.0                      # m/s, cut-in
  v_rated: 11.5                   # m/s (crates/rotor RATED_WIND_SPEED)
  v_max: 25.0                     # m/s, cut-out
  max_pitch_rate: 0.1745          # rad/s (10 deg/s)
  max_torque_rate: 30000.0        # N.m/s on the generator shaft (about 3.8 rated torques per second)
  rated_power: 1.5e6              # W
  bld_edgewise_freq: 11.9         # rad/s (1.9 Hz, WindPACT 1.5 MW class)
  bld_flapwise_freq: 8.8          # rad/s (1.4 Hz)

controller_params:
  LoggingLevel: 0                 # no debug file at every call
  F_LPFType: 2                    # second-order low-pass on generator speed
  F_NotchType: 0
  IPC_ControlMode: 0
  VS_ControlMode: 2               # k omega^2 below rated, constant power above (TSR tracking in region 2 with the PI)
  VS_ConstPower: 0
  PC_ControlMode: 1               # gain-scheduled PI pitch control
  Y_ControlMode: 0
  SS_Mode: 1                      # setpoint smoother: torque and pitch loops do not fight near rated
  WE_Mode: 0                      # measured hub wind speed, no estimator
  PS_Mode: 0                      # no peak shaving
  SD_Mode: 0
  Fl_Mode: 0
  Flp_Mode: 0
  TD_Mode: 0
  zeta_pc: [1.0]                  # the toolbox default: the pitch loop critically damped
  omega_pc: [0.8]                 # rad/s; class A rotor-effective wind: docs/controller.md
  U_pc: [14.0]
  zeta_vs: 0.7
  omega_vs: 0.4
  max_torque_factor: 1.1
  # Fine pitch 0: the Rotor's design pitch, at which it makes 1.5 MW at 11.5 m/s and rated speed.
  # Its Cp optimum there is 0.380 at TSR 9, which tune.py passes as TSR_operational; the surface's
  # own optimum (Cp 0.435 at TSR 8.5, -4 deg) is another pitch's. At -6 deg the blade stalls as the
  # tip-speed ratio falls towards rated wind (Cp 0.25 at TSR 6.5, 1.11 MW at 11.5 m/s).
  min_pitch: 0.0
