# The case-11 F-16, trimmed as in f16_level.yaml, with an elevator doublet from a control history
# (f16_doublet.csv: +/-1 deg about the trim setting, 1 s each, from t = 2 s): the short-period and
# phugoid responses, flown with the fixed-step RK4 at 100 Hz (deterministic, for replay).
name: f16_doublet
units: ft
vehicle:
  aero: models/F16_aero.dml
  propulsion: models/F16_prop.dml
  inertia: models/F16_inertia.dml
  inertia_inputs: {vrsPositionOfCM: 25.0}
earth: wgs84
initial: {latitude: 36.0191666667, longitude: -75.6744444444, altitude: 10013.0}
trim:
  kind: level
  speed: 565.6854
  altitude: 10013.0
  heading: 45.0
  controls:
    - {name: elevatorDeflection, lower: -25.0, upper: 25.0, initial: -3.0}
    - {name: powerLeverAngle, lower: 0.0, upper: 100.0, initial: 15.0}
controls: {aileronDeflection: 0.0, rudderDeflection: 0.0}
control_history: f16_doublet.csv
duration: 20.0
output_step: 0.05
integrator: {method: rk4, step: 0.01}
