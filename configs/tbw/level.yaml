# TBW-I in level flight at its configured condition (787.73 ft/s, 0.0006 slug/ft^3: ISA 39,470 ft), the
# vehicle its own deck and mass block (`mdao deck`) with the thrust of thrust.dml, trimmed by elevator and
# throttle, then flown hands-off for 60 s over a flat Earth: it holds its altitude to within 1 ft
# (tests/mdao/test_config_modes.py).
name: tbw_level
units: ft
vehicle:
  aircraft: aircraft.yaml
  propulsion: thrust.dml
earth: flat
initial: {altitude: 39470.0}
trim:
  kind: level
  speed: 787.73
  altitude: 39470.0
  heading: 0.0
  controls:
    - {name: elevator, lower: -20.0, upper: 20.0, initial: 0.0}
    - {name: throttle, lower: 0.0, upper: 1.0, initial: 0.3}
controls: {aileron: 0.0, rudder: 0.0}
duration: 60.0
output_step: 0.5
integrator: {method: DOP853, rtol: 1.0e-10, atol: 1.0e-10}
