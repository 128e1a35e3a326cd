# NASA check case 11: the F-16 trimmed for level flight at 10,013 ft and 565.685 ft/s (335 KTAS),
# heading 45 deg, over Kitty Hawk (36.0192 N, 75.6744 W), SAS off, CG at 25 % MAC, then flown open
# loop for 180 s over the rotating WGS-84 Earth (NASA/TM-2015-218675; models in models/).
name: f16_level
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
duration: 180.0
output_step: 0.5
integrator: {method: DOP853, rtol: 1.0e-8, atol: 1.0e-8}
