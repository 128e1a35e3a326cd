# Broken on purpose: symmetric surface in symmetry plane. Expected: surfaces[0](wing).symmetric: set symmetric: false
name: broken_symmetric_surface_in_symmetry_plane
units: {length: m, mass: kg}
reference: {area: 10.0, chord: 1.0, span: 10.0, cg: [0.25, 0.0, 0.0]}
surfaces:
  - name: wing
    role: vtail
    symmetric: true
    sections:
      - {le: [0.0, 0.0, 0.0], chord: 1.0, twist: 0.0, airfoil: naca0012}
      - {le: [0.5, 0.0, 2.0], chord: 1.0, twist: 0.0, airfoil: naca0012}
    panels: {chordwise: 4, spanwise: 10, spacing: cosine}
    controls:
      - {name: aileron, eta: [0.6, 0.9], hinge: 0.75, gain: 1.0, sign_dup: -1}
bodies:
  - {name: fuselage, role: fuselage, length: 8.0, max_diameter: 1.0, nose_length: 2.0, tail_length: 4.0, position: [-2.0, 0.0, 0.0], symmetric: false}
mass:
  mass: 500.0
  cg: [0.25, 0.0, 0.0]
  inertia: {Ixx: 500.0, Iyy: 800.0, Izz: 1200.0, Ixz: 0.0}
flight: {mach: 0.1, altitude: 1000.0, alpha: 2.0}
