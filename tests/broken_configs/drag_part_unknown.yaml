# Broken on purpose: a drag build-up option names a part the aircraft does not have. Expected: fidelity.drag.laminar_fraction.fuselag: 'fuselag' is not a surface or body
name: broken_drag_part_unknown
units: {length: m, mass: kg}
reference: {area: 10.0, chord: 1.0, span: 10.0, cg: [0.25, 0.0, 0.0]}
surfaces:
  - name: wing
    role: wing
    symmetric: true
    sections:
      - {le: [0.0, 0.0, 1.0], chord: 1.0, twist: 0.0, airfoil: naca0012}
      - {le: [0.0, 5.0, 1.0], chord: 1.0, twist: 0.0, airfoil: naca0012}
    panels: {chordwise: 4, spanwise: 10, spacing: cosine}
bodies:
  - {name: fuselage, role: fuselage, length: 8.0, max_diameter: 1.0, nose_length: 2.0, tail_length: 4.0, position: [-2.0, 0.0, 0.0], symmetric: false}
mass:
  mass: 500.0
  cg: [0.25, 0.0, 0.0]
  inertia: {Ixx: 500.0, Iyy: 800.0, Izz: 1200.0, Ixz: 0.0}
flight: {mach: 0.1, altitude: 1000.0, alpha: 2.0}
fidelity:
  drag: {laminar_fraction: {fuselag: 0.3}}
