# ASW-24: maximise L/D at the best-glide CL (0.54 at 100.6 km/h and 350 kg, sea level: derived from
# the XCSoar polar point and the mass in aircraft.yaml) over wing twist, with the lifting line:
# at fixed CL this is minimum CD (issue 7's example).
name: asw24_max_ld
aircraft: aircraft.yaml
points:
  - {name: glide, alpha: 2.0}
design_variables:
  - {name: wing:twist, lower: -6.0, upper: 4.0, units: deg}
  - {name: flight:alpha, point: glide, lower: -4.0, upper: 10.0, units: deg}
constraints:
  - {name: aero:CL, point: glide, equals: 0.54}
objective: {name: aero:CD, point: glide, ref: 0.01}
driver: {type: optimize, optimizer: SLSQP, maxiter: 40, tol: 1.0e-8}
