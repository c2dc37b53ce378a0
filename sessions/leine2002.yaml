# The set-up of Leine, van Campen & Keultjes (2002), "Stick-slip Whirl Interaction in
# Drillstring Dynamics", J. Vib. Acoust. 124, 209-220: the parameter values of Appendix C.
schema_version: 3
name: leine2002
description: "Leine, van Campen & Keultjes (2002), Appendix C"
params:
  m: 1.0        # rotor mass [kg]
  c: 0.3        # lateral structural damping [N s/m]
  k: 1.0        # lateral bending stiffness [N/m]
  m_f: 1.0      # added fluid mass [kg]
  D: 0.1        # fluid damping [N s/m]
  R: 2.0        # rotor radius [m]
  R_b: 3.0      # stator (borehole) radius [m]; clearance R_c = R_b - R = 1 m
  k_b: 50.0     # wall contact stiffness [N/m]
  c_b: 30.0     # wall contact damping [N s/m] (listed in Appendix C, used by no equation)
  mu_b: 0.5     # rotor-wall friction coefficient
  B1: 0.1       # nonlinear fluid stiffness [N/m^3]
  B2: 0.0       # nonlinear fluid damping [N s/m^3]
  J: 1.0        # rotor inertia [kg m^2]
  k_phi: 1.0    # torsional stiffness [N m]
  T0: 0.2       # bit friction torque level [N m]
  delta: 0.3    # friction curve decay [s]
omega: 1.0      # rotary-table speed of the default simulation [rad/s]
continuation:
  omega_max: 6.0  # the branches are followed up to this rotary speed [rad/s]
shipped: true  # a template: the notebook saves work on it under a new name (s asks), never over it
