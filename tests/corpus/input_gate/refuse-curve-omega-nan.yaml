# A version-3 session with a two-parameter curve (H1 of Fig. 8 in B2), cut to two points; a point's omega is NaN.
schema_version: 3
name: leine2002
description: Leine, van Campen & Keultjes (2002), Appendix C
params:
  m: 1.0
  c: 0.3
  k: 1.0
  m_f: 1.0
  D: 0.1
  R: 2.0
  R_b: 3.0
  k_b: 50.0
  c_b: 30.0
  mu_b: 0.5
  B1: 0.1
  B2: 0.0
  J: 1.0
  k_phi: 1.0
  T0: 0.2
  delta: 0.3
omega: 1.0
continuation:
  omega_max: 6.0
view:
  figure: 6
  projection: figure
curves:
- figure: 8
  bifurcation: H1
  curve: hopf
  mode: bit slip+ | wall free
  param: B2
  params:
    m: 1.0
    c: 0.3
    k: 1.0
    m_f: 1.0
    D: 0.1
    R: 2.0
    R_b: 3.0
    k_b: 50.0
    c_b: 30.0
    mu_b: 0.5
    B1: 0.1
    B2: 0.0
    J: 1.0
    k_phi: 1.0
    T0: 0.2
    delta: 0.3
  from: 0.001
  to: 1.0
  omega_at_to: 2.8359791844297115
  stop:
    reason: left_window
    lambda: 1.0111482392903393
  codim2_points:
  - kind: generalised_hopf
    omega: 2.790707016357071
    p: 0.26732749237698106
    located: true
  - kind: generalised_hopf
    omega: 2.88083327318763
    p: 0.579517644091238
    located: true
  points:
  - omega: .nan
    p: 0.0009999999999999731
    state:
    - 0.2885273168595038
    - 1.633435061520394e-34
    - 0.3177791870278804
    - -0.12143121065933982
    - 0.0
    frequency: 1.0360400978745457
    tests:
      generalised_hopf: 0.023341400674745934
      bogdanov_takens: 1.0733790844038982
    eigenvalues:
    - - -3.0531133177191805e-16
      - 1.0360400978745474
    - - -3.0531133177191805e-16
      - -1.0360400978745474
    - - -0.0038044735506594005
      - 0.0
    - - -0.1895200403926186
      - 0.6198448153185566
    - - -0.1895200403926186
      - -0.6198448153185566
  - omega: 2.5409489646858203
    p: 0.0018991749819413184
    state:
    - 0.2887413401259343
    - -2.4773460163478373e-30
    - 0.3179956526245488
    - -0.1214425795903328
    - 0.0
    frequency: 1.036082828004205
    tests:
      generalised_hopf: 0.022899190535780364
      bogdanov_takens: 1.0734676264851908
    eigenvalues:
    - - -3.677613769070831e-16
      - 1.0360828280042074
    - - -3.677613769070831e-16
      - -1.0360828280042074
    - - -0.003914455516977208
      - 0.0
    - - -0.1895059135731995
      - 0.6195409573443208
    - - -0.1895059135731995
      - -0.6195409573443208
