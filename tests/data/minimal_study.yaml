# A small optimisation on tests/data/minimal_valid.yaml: minimum induced drag at CL 0.3.
name: minimal_min_cdi
aircraft: minimal_valid.yaml
points:
  - {name: cruise, mach: 0.1, alpha: 3.0}
design_variables:
  - {name: wing:twist, lower: -5.0, upper: 5.0, units: deg}
  - {name: flight:alpha, point: cruise, lower: 0.0, upper: 8.0, units: deg}
constraints:
  - {name: aero:CL, point: cruise, equals: 0.3}
objective: {name: aero:CDi, point: cruise, ref: 0.01}
driver: {type: optimize, optimizer: SLSQP, maxiter: 30, tol: 1.0e-8}
