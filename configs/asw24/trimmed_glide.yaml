# ASW-24: minimum trimmed drag at the best-glide CL (0.54 at 100.6 km/h and 350 kg, sea level: the
# XCSoar polar point [S20] and the mass in aircraft.yaml), over wing twist and the elevator, with the
# lifting line, the fuselage build-up and the aircraft's Cm = 0 (surfaces and fuselage) about the configured cg
# (a driver-level trim).
name: asw24_trimmed_glide
aircraft: aircraft.yaml
points:
  - {name: glide, alpha: 2.0}
design_variables:
  - {name: wing:twist, lower: -6.0, upper: 4.0, units: deg}
  - {name: flight:alpha, point: glide, lower: -4.0, upper: 10.0, units: deg}
  - {name: control:elevator, point: glide, lower: -20.0, upper: 20.0, units: deg}
constraints:
  - {name: aero:CL, point: glide, equals: 0.54}
  - {name: aero:Cm_aircraft, point: glide, equals: 0.0}   # the lifting surfaces' and the fuselage's
objective: {name: aero:CD, point: glide, ref: 0.01}
driver: {type: optimize, optimizer: SLSQP, maxiter: 100, tol: 1.0e-10}
