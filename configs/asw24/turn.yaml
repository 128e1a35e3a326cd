# ASW-24 in a steady gliding turn at 100 km/h, 300 m, ISA, banked about 45 deg: turn rate
# g tan(45 deg) / V = 9.80665 / 27.7778 rad/s = 20.228 deg/s. The trim finds the bank and the glide
# angle; the run shows the circle holds (turn radius V / turn rate = 78.7 m) for one full turn.
name: asw24_turn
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
  turn_rate: 20.228
  flight_path: -2.0      # deg, first guess
  controls:
    - {name: elevator, lower: -25.0, upper: 25.0, initial: -8.0}
    - {name: aileron, lower: -20.0, upper: 20.0, initial: 0.0}
    - {name: rudder, lower: -30.0, upper: 30.0, initial: 2.0}
controls: {}
duration: 18.0
output_step: 0.25
integrator: {method: DOP853, rtol: 1.0e-9, atol: 1.0e-9}
