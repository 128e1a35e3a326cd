# TBW-I: design of experiments over wing span and strut attachment station at Mach 0.7 and a fixed
# CL of 0.5 (each case solves alpha for it: `CL:` on the point), so the cases compare at equal lift.
# Latin hypercube; every case records its constraint (the strut's share of the lift, which sizes it)
# and its L/D besides the objective. Issue 7's example, posed as issue 19 asks.
name: tbw_doe_span_strut
aircraft: aircraft.yaml
points:
  - {name: cruise, mach: 0.7, CL: 0.5, alpha: 2.0}
design_variables:
  - {name: wing:span, lower: 160.0, upper: 190.0, units: ft}
  - {name: strut:attach_eta, lower: 0.72, upper: 0.90}
constraints:
  - {name: aero:CL_strut, point: cruise, upper: 0.1}
objective: {name: aero:CDi, point: cruise}
driver: {type: doe, doe: lhs, samples: 12}
recorder: {record: [aero:L_over_D, aero:CD, flight:alpha]}
