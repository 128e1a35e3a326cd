# ASW-24 in a steady glide at 100 km/h, 300 m, ISA: the vehicle is the configuration itself (its
# aerodynamic deck from its own stages, `mdao deck`, and its mass block), trimmed in a steady glide at
# the glide angle it finds (compare `mdao performance configs/asw24 --altitude 300` at 100 km/h), then
# flown hands-off for 60 s.
name: asw24_glide
units: m
vehicle:
  aircraft: aircraft.yaml
earth: flat
initial: {latitude: 0.0, longitude: 0.0, altitude: 300.0}
trim:
  kind: glide
  speed: 27.7778
  altitude: 300.0
  heading: 0.0
  flight_path: -2.0      # deg, first guess; the trim finds the glide angle
  controls:
    - {name: elevator, lower: -25.0, upper: 25.0, initial: -5.0}
controls: {aileron: 0.0, rudder: 0.0}
duration: 60.0
output_step: 0.5
integrator: {method: DOP853, rtol: 1.0e-9, atol: 1.0e-9}
