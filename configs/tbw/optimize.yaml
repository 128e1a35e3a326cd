# TBW-I: minimise induced drag at CL 0.5, Mach 0.7, over wing twist and the strut attachment station
# (issue 7's example). Gradients come from the geometry's complex step and the VLM's adjoint.
name: tbw_min_cdi
aircraft: aircraft.yaml
points:
  - {name: cruise, mach: 0.7, alpha: 2.0}
design_variables:
  - {name: wing:twist, lower: -5.0, upper: 5.0, units: deg}
  - {name: strut:attach_eta, lower: 0.71, upper: 0.95}   # within the wing segment between the aileron sections
  - {name: flight:alpha, point: cruise, lower: 0.0, upper: 6.0, units: deg}
constraints:
  - {name: aero:CL, point: cruise, equals: 0.5}
objective: {name: aero:CDi, point: cruise, ref: 0.01}
driver: {type: optimize, optimizer: SLSQP, maxiter: 30, tol: 1.0e-6}
