altitude_and_speed:
  message: either altitude, or speed and density
  path: flight
attach_to_unknown_surface:
  message: host surface 'wong' does not exist
  path: surfaces[1](strut).attach[0].surface
bad_naca_designation:
  message: unsupported 5-digit mean line
  path: surfaces[0](wing).sections[0].airfoil
bad_role:
  message: '''wing'', ''htail'''
  path: surfaces[0](wing).role
bad_units:
  message: '''m'' or ''ft'''
  path: units.length
body_nose_and_tail_too_long:
  message: exceeds length
  path: bodies[0](fuselage)
chord_not_a_number:
  message: valid number
  path: surfaces[0](wing).sections[0].chord
coincident_surfaces:
  message: coincides with surface 'wing'
  path: surfaces[1](wing_copy).sections
control_eta_reversed:
  message: must be greater than eta start
  path: surfaces[0](wing).controls[0](aileron)
duplicate_surface_name:
  message: used twice
  path: surfaces[1](wing).name
duplicate_yaml_key:
  message: duplicate key 'name'
  path: name
hinge_outside_chord:
  message: less than 1
  path: surfaces[0](wing).controls[0](aileron).hinge
inertia_not_physical:
  message: triangle inequality
  path: mass.inertia
missing_airfoil_file:
  message: not found
  path: surfaces[0](wing).sections[0].airfoil
missing_reference:
  message: required key is missing
  path: reference
nan_value:
  message: finite number
  path: reference.area
negative_chord:
  message: greater than 0
  path: surfaces[0](wing).sections[0].chord
negative_y_on_symmetric:
  message: y = -6 < 0 on a symmetric surface
  path: surfaces[0](wing).sections[2].le
not_a_mapping:
  message: must hold a mapping
  path: ''
panel_count_zero:
  message: greater than or equal to 1
  path: surfaces[0](wing).panels.chordwise
sections_fold_back:
  message: fold back on themselves
  path: surfaces[0](wing).sections[2].le
strut_end_floating:
  message: meets no other surface or body
  path: surfaces[1](strut).sections[0].le
strut_tip_off_its_host:
  message: tolerance
  path: surfaces[1](strut).attach[0]
symmetric_surface_in_symmetry_plane:
  message: 'set symmetric: false'
  path: surfaces[0](wing).symmetric
unknown_key:
  message: unknown key 'fidelty' (did you mean 'fidelity'?)
  path: fidelty
yaml_syntax_error:
  message: YAML syntax error
  path: ''
zero_area:
  message: greater than 0
  path: reference.area
zero_length_segment:
  message: zero-length segment
  path: surfaces[0](wing).sections[2].le
old_fidelity_keys:
  message: "'compressibility' is now fidelity.aero.compressibility"
  path: fidelity
drag_part_unknown:
  message: '''fuselag'' is not a surface or body of this aircraft'
  path: fidelity.drag.laminar_fraction.fuselag
