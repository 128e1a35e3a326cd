# Schleicher ASW 24, 15 m Standard Class sailplane, T-tail [S0, S22].
# Sources: keys of ../shared/reference/aircraft/SOURCES.md (file asw24.yaml). Span, area and polar masses
# are published/third-party; planform taper, airfoil, tails and inertia are estimates, marked as such.
name: asw24
units: {length: m, mass: kg}
reference:
  area: 10.0         # [S20] [S21] wing area, consistent with 15^2 / 22.5
  chord: 0.6986      # derived: MAC of the trapezoid below, 2/3 c_r (1 + l + l^2)/(1 + l) (mdao check reports it)
  span: 15.0         # [S0] span
  cg: [2.41, 0.0, 0.0]    # estimate: 30 % of the MAC behind the wing root LE
surfaces:
  - name: wing
    role: wing
    symmetric: true
    sections:   # estimate: single trapezoid, taper 0.45 (asw24.yaml estimates), c/4 line unswept, dihedral 3 deg
      - {le: [2.20, 0.0, 0.0], chord: 0.9195, twist: 0.0, airfoil: ../airfoils/du84132v.dat, polars: [{file: ../airfoils/polars/du84132v_re1.5e6.csv, re: 1.5e6}]}   # root chord derived: 2 S / (b (1 + 0.45))
      - {le: [2.3264, 7.4897, 0.3925], chord: 0.4138, twist: -2.0, airfoil: ../airfoils/du84132v.dat, polars: [{file: ../airfoils/polars/du84132v_re1.5e6.csv, re: 1.5e6}]}  # tip: y = 7.5 cos 3, z = 7.5 sin 3; washout estimate
      # airfoil estimate: DU 84-132V3 (Delft, Boermans family) stands in for the unverified DU 84-158 [asw24.yaml]
    panels: {chordwise: 6, spanwise: 30, spacing: cosine}
    controls:
      - {name: aileron, eta: [0.55, 0.97], hinge: 0.80, gain: 1.0, sign_dup: -1}   # estimate
  - name: htail
    role: htail
    symmetric: true
    sections:   # estimate: 0.9 m^2, 2.6 m span, tail arm 4.2 m (asw24.yaml estimates.tail), on top of the fin
      - {le: [6.48, 0.0, 1.20], chord: 0.346, twist: 0.0, airfoil: naca0012, polars: [{file: ../airfoils/polars/naca0012_re6e6.csv, re: 6.0e6}]}
      - {le: [6.48, 1.30, 1.20], chord: 0.346, twist: 0.0, airfoil: naca0012, polars: [{file: ../airfoils/polars/naca0012_re6e6.csv, re: 6.0e6}]}
    panels: {chordwise: 4, spanwise: 8, spacing: cosine}
    controls:
      - {name: elevator, eta: [0.0, 1.0], hinge: 0.65, gain: 1.0, sign_dup: 1}   # estimate
  - name: fin
    role: vtail
    symmetric: false
    sections:   # estimate: 1.0 m^2 fin (asw24.yaml estimates.tail), 1.2 m high, chords 1.0 / 0.667 m
      - {le: [5.90, 0.0, 0.0], chord: 1.0, twist: 0.0, airfoil: naca0012, polars: [{file: ../airfoils/polars/naca0012_re6e6.csv, re: 6.0e6}]}
      - {le: [6.30, 0.0, 1.20], chord: 0.667, twist: 0.0, airfoil: naca0012, polars: [{file: ../airfoils/polars/naca0012_re6e6.csv, re: 6.0e6}]}
    panels: {chordwise: 4, spanwise: 6, spacing: cosine}
    controls:
      - {name: rudder, eta: [0.0, 1.0], hinge: 0.6, gain: 1.0, sign_dup: 1}   # estimate
bodies:
  - {name: fuselage, role: fuselage, length: 6.5, max_diameter: 0.62, nose_length: 1.2, tail_length: 4.3, position: [0.0, 0.0, -0.15], symmetric: false}
    # estimate: typical 15 m sailplane fuselage with a tail boom
mass:
  mass: 350.0        # [S20] XCSoar polar reference mass (35 kg/m^2)
  cg: [2.41, 0.0, 0.0]    # estimate: as reference.cg
  inertia: {Ixx: 1500.0, Iyy: 950.0, Izz: 2400.0, Ixz: 0.0}   # estimate: asw24.yaml estimates.inertia_dry_with_90kg_pilot
flight:
  mach: 0.082        # derived: 27.94 m/s / 340.3 m/s
  speed: 27.94       # derived: best-glide speed 100.6 km/h of the [S20] polar
  density: 1.225     # ISA sea level
  alpha: 2.0
  beta: 0.0
# polars: NeuralFoil tables (configs/airfoils/README.md); fidelity.airfoil {method: viscous_panel} computes them with the
# viscous panel code instead (sections without configured tables)
fidelity:
  aero: {method: lifting_line, control_point: quarter}
  airfoil: {method: table}
