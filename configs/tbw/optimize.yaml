# TBW-I: minimise induced drag at CL 0.5, Mach 0.7 (issue 7's example, posed as issue 19 asks):
# - twist of the wing, the strut and the jury as B-spline changes added to the configuration's twist
#   (wing:twist_cp etc.; components/geometry/bspline.py), so the optimiser moves smooth distributions,
#   not one section against its neighbour;
# - the strut attachment station, kept clear of the aileron sections (eta 0.705 and 0.956) that bound
#   its wing segment: strips between a moved station and a fixed section break are compressed;
# - the angle of attack, for the lift constraint.
# Gradients: the geometry's complex step and the lattice's adjoint (compiled Biot-Savart gradients).
# Converges (SLSQP success) in about 17 s on one core (benchmarks/optimize_speed.py).
name: tbw_min_cdi
aircraft: aircraft.yaml
points:
  - {name: cruise, mach: 0.7, alpha: 2.0}
design_variables:
  - {name: wing:twist_cp, lower: -6.0, upper: 6.0, units: deg, bspline: {control_points: 8}}
  - {name: strut:twist_cp, lower: -8.0, upper: 8.0, units: deg, bspline: {control_points: 5}}
  - {name: jury:twist_cp, lower: -8.0, upper: 8.0, units: deg, bspline: {control_points: 2, degree: 1}}
  - {name: strut:attach_eta, lower: 0.72, upper: 0.90}
  - {name: flight:alpha, point: cruise, lower: 0.0, upper: 6.0, units: deg}
constraints:
  - {name: aero:CL, point: cruise, equals: 0.5}
objective: {name: aero:CDi, point: cruise, ref: 0.01}
driver: {type: optimize, optimizer: SLSQP, maxiter: 100, tol: 1.0e-6}
