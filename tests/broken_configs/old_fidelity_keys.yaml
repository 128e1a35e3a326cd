# Broken on purpose: the flat fidelity block of earlier versions. Expected: a pointer to the per-discipline blocks.
# The valid aircraft every file in broken_configs/ is one mistake away from.
name: broken_old_fidelity_keys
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
    controls:
      - {name: aileron, eta: [0.6, 0.9], hinge: 0.75, gain: 1.0, sign_dup: -1}
  - name: strut
    role: strut
    symmetric: true
    sections:
      - {le: [0.2, 0.4, -0.2], chord: 0.2, airfoil: naca0012}
      - {le: [0.3, 2.5, 1.0], chord: 0.2, airfoil: naca0012}
    panels: {chordwise: 2, spanwise: 4}
    attach:
      - {end: tip, surface: wing, eta: 0.5, xc: 0.3}
bodies:
  - {name: fuselage, role: fuselage, length: 8.0, max_diameter: 1.0, nose_length: 2.0, tail_length: 4.0, position: [-2.0, 0.0, 0.0], symmetric: false}
mass:
  mass: 500.0
  cg: [0.25, 0.0, 0.0]
  inertia: {Ixx: 500.0, Iyy: 800.0, Izz: 1200.0, Ixz: 0.0}
flight: {mach: 0.1, altitude: 1000.0, alpha: 2.0}
fidelity: {aero: vlm, airfoil: tbvor, compressibility: pg}
