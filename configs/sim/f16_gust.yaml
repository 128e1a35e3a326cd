# The case-11 F-16, trimmed as in f16_level.yaml, through a vertical 1-cosine gust of 20 ft/s (up)
# over 2 s from t = 1 s: the short-period response to a gust, then the phugoid.
name: f16_gust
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
disturbances:
  - {kind: one_minus_cosine, axes: ned, start: 1.0, duration: 2.0, amplitude: [0.0, 0.0, -20.0]}
duration: 10.0
output_step: 0.05
