# The F-16 of NASA check case 11 (NASA/TM-2015-218675; models in models/) for `mdao fly`: trimmed for
# level flight at 10,013 ft and 335 KTAS over Kitty Hawk, then flown from the cockpit page. The aero
# model takes aileron and rudder through linear terms with no table of their own, so their travel is
# given here: full stick and pedal are 21.5 and 30 deg, as the check cases' own control law scales them
# (models/F16_control.dml: aileronDeflection = -21.5 totLatStk, rudderDeflection = -30 totPedal, with
# the stick and pedal inputs in -1..1). The elevator's travel is its tables' and the throttle's the
# propulsion model's.
name: f16_fly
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
cockpit:
  roll: {control: aileronDeflection, lower: -21.5, upper: 21.5}
  yaw: {control: rudderDeflection, lower: -30.0, upper: 30.0}
duration: 60.0
output_step: 0.5
