# NASA check case 13.1: the F-16 with its stability augmentation and autopilot (F16_control.dml) in
# the loop, from the case-11 trim, commanded 100 ft up at t = 5 s (altitude at 20 s: 10,112-10,113 ft
# in the reference simulations). Commands and autopilot switches are controls of the control law.
name: f16_altitude_step
units: ft
vehicle:
  aero: models/F16_aero.dml
  propulsion: models/F16_prop.dml
  inertia: models/F16_inertia.dml
  inertia_inputs: {vrsPositionOfCM: 25.0}
  control: models/F16_control.dml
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
controls: {aileronDeflection: 0.0, rudderDeflection: 0.0, sasOn: 1.0, apOn: 1.0, keasCmd: 287.8809,
           latOffset: 0.0, baseChiCmd: 45.0, throttle: 0.0, longStk: 0.0, latStk: 0.0, pedal: 0.0}
control_history: f16_altitude_step.csv
duration: 20.0
output_step: 0.1
integrator: {method: DOP853, rtol: 1.0e-8, atol: 1.0e-8}
