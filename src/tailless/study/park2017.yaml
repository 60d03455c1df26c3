# The study of Park et al. (2017), "Stability and Control of Tailless Aircraft Using
# Variable-Fidelity Aerodynamic Analysis", J. Aircraft 54(6), Sec. V and Tables 2-9, as a
# tailless study file (tailless study --config FILE; this one is the default).
# Copy it to start a study of your own aircraft: see docs/study-files.md.
title: Park et al. (2017) study repeated with tailless
aircraft: ice101
paper: true            # set the paper's published numbers beside ours (its ICE 101 only)
fidelity: panel
category: A
air:                   # the SARL tunnel condition of Table 3
  mach: 0.3
  density: 1.10557
  temperature: 287.371
alpha_sweep_deg: "-4:30:2"
surface_alpha_deg: 3.76           # Table 2; its solve keeps the surface for Cp pictures
conditions:                       # the derivative sets (every control) and linear models
  trim: {alpha_deg: 1.63, mass: balanced}       # the paper gives no mass: weight = lift
  climb: {alpha_deg: 9.97, mass: balanced}
  sideslip: {alpha_deg: 3.76, beta_deg: 5.0, mass: balanced}
trims:
  our trim: {mass: aircraft}      # the built-in model's own mass at the tunnel's speed
derivative_sweep_deg: "0:28:4"
effectors: [amt_right, dlef_right, ssd_right]   # Figs. 23-25
effector_deflection_deg: 30
levels: true                      # the cheaper fidelities beside the study's
levels_alpha_deg: 4
cross_check: true                 # the other fidelity's flow derivatives at 'trim'
cross_check_at: trim
vortex_lift: true
dynamic:                          # the paper's short periods are k 0.021 and 0.066 at M 0.3
  k: 0.05
  sweep_k: [0.02, 0.05, 0.1, 0.2, 0.5, 1.0]
  at: trim
