# P92-J power-off stall: the configuration itself (its deck from its own stages and its mass block),
# trimmed in a glide at 90 km/h and 1000 m (ISA), then a 1 kt/s deceleration into the stall by the
# stabilator history in stall.csv, and recovery. The seed's three consecutive flight-test stalls need its
# recorded stabilator history, which is not public: an open-loop repeat of this one from the recovery's
# state does not return to the trim and is not a stall test.
name: p92j_stall
units: m
vehicle:
  aircraft: aircraft.yaml
earth: flat
initial: {latitude: 0.0, longitude: 0.0, altitude: 1000.0}
trim:
  kind: glide
  speed: 25.0
  altitude: 1000.0
  heading: 0.0
  flight_path: -3.0      # deg, first guess
  controls:
    - {name: stabilator, lower: -20.0, upper: 20.0, initial: -6.0}
controls: {aileron: 0.0, rudder: 0.0, flap: 0.0}
control_history: stall.csv
duration: 22.0
output_step: 0.05
outside_tables: clamp
integrator: {method: DOP853, rtol: 1.0e-8, atol: 1.0e-8}
