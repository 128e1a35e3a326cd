# TBW-I: minimum trimmed total drag at CL 0.5, Mach 0.7 (induced + build-up + Korn wave drag), over wing
# twist and the elevator, with Cm = 0 about the configured cg and the static margin held at or above 5 %
# (the stability stage in the group). Gradients: geometry complex step, VLM adjoint, build-up complex step.
# Measured: 25 evaluations, CD 0.03008 (L/D 16.6), static margin 0.42 (inactive), 320 s on 2 cores; 65 s
# without the stability stage, whose partials dominate (issue 24).
name: tbw_trimmed_cruise
aircraft: aircraft.yaml
fidelity: {stability: {method: derivatives}}
points:
  - {name: cruise, mach: 0.7, alpha: 2.0}
design_variables:
  - {name: wing:twist, lower: -5.0, upper: 5.0, units: deg}
  - {name: flight:alpha, point: cruise, lower: 0.0, upper: 6.0, units: deg}
  - {name: control:elevator, point: cruise, lower: -15.0, upper: 15.0, units: deg}
constraints:
  - {name: aero:CL, point: cruise, equals: 0.5}
  - {name: aero:Cm, point: cruise, equals: 0.0}
  - {name: stab:static_margin, point: cruise, lower: 0.05}
objective: {name: aero:CD, point: cruise, ref: 0.01}
driver: {type: optimize, optimizer: SLSQP, maxiter: 30, tol: 1.0e-6}
