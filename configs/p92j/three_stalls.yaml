# P-92J: three consecutive power-off stalls, as in the seed's flight test (whose recorded stabilator
# history is not public): from the 90 km/h glide trim at 1000 m (ISA), each a 1 kt/s deceleration on the
# trim stabilator, a pull into the break, a push and recovery to the glide, driven by three_stalls.csv
# (made by three_stalls_pilot.py, whose docstring gives the procedure). RK4 at 0.01 s on the recording's
# steps: this file flies the recorded flight exactly.
name: p92j_three_stalls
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
control_history: three_stalls.csv
duration: 90.25
output_step: 0.05
outside_tables: clamp
integrator: {method: rk4, step: 0.01}
