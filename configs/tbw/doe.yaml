# TBW-I: design of experiments over wing span and strut attachment station at alpha 2.5, Mach 0.7
# (issue 7's example), Latin hypercube.
name: tbw_doe_span_strut
aircraft: aircraft.yaml
points:
  - {name: cruise, mach: 0.7, alpha: 2.5}
design_variables:
  - {name: wing:span, lower: 160.0, upper: 190.0, units: ft}
  - {name: strut:attach_eta, lower: 0.71, upper: 0.95}
objective: {name: aero:CDi, point: cruise}
driver: {type: doe, doe: lhs, samples: 12}
