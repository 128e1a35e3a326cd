# Tecnam P92-J: strut-braced high wing, stabilator, 80 hp Rotax 912 [S0 seed AEREO/DYNASIM paper].
# Sources: keys of ../shared/reference/aircraft/SOURCES.md (file tecnam_p92j.yaml). The P92-J's own span,
# area, tail and masses are gaps in the public record (TCDS A.412 section A.III was not readable), so most
# numbers are marked 'estimate:' with their basis. Replace them with TCDS/AFM values when available.
name: p92j
units: {length: m, mass: kg}
reference:
  area: 13.44        # derived: rectangular wing, 9.6 m x 1.40 m (see wing)
  chord: 1.40        # [S32] Echo Super chord (12.18 m^2 / 8.7 m), rectangular wing [S33]
  span: 9.6          # estimate: P92-J span > 8.7 m of the shortened-wing JS [S31]; ~9.6 m recollection, unverified
  cg: [1.95, 0.0, 0.30]   # estimate: 25 % chord behind the wing LE, 0.3 m above the fuselage axis
surfaces:
  - name: wing
    role: wing
    symmetric: true
    sections:   # estimate: high wing on the cabin roof (z 0.6 m), LE 1.6 m aft of the nose, dihedral 1.5 deg
      - {le: [1.60, 0.0, 0.60], chord: 1.40, twist: 0.0, airfoil: naca4415, polars: [{file: ../airfoils/polars/naca4415_re3e6.csv, re: 3.0e6}]}   # airfoil estimate: 15 % cambered stand-in for the seed's 'modified Goettingen' section (coordinates not public)
      - {le: [1.60, 4.798, 0.726], chord: 1.40, twist: 0.0, airfoil: naca4415, polars: [{file: ../airfoils/polars/naca4415_re3e6.csv, re: 3.0e6}]}  # tip: y = 4.8 m x cos(1.5 deg), z = 4.8 x sin(1.5 deg) + 0.6
    panels: {chordwise: 6, spanwise: 24, spacing: cosine}
    controls:
      - {name: aileron, eta: [0.55, 0.97], hinge: 0.75, gain: 1.0, sign_dup: -1}   # estimate: typical light-aircraft aileron
      - {name: flap, eta: [0.08, 0.55], hinge: 0.75, gain: 1.0, sign_dup: 1}      # estimate: P92 plain/slotted flaps inboard [S31]
  - name: strut
    role: strut
    symmetric: true
    sections:   # estimate: one streamlined strut per side, lower fuselage side to 55 % semispan
      - {le: [1.95, 0.50, -0.20], chord: 0.16, twist: 0.0, airfoil: naca0018}
      - {le: [2.02, 2.6393, 0.6691], chord: 0.16, twist: 0.0, airfoil: naca0018}  # on the wing at eta 0.55, x/c 0.30
    panels: {chordwise: 2, spanwise: 8, spacing: cosine}   # cosine: strips clustered at both junctions (VLM junction rule)
    attach:
      - {end: tip, surface: wing, eta: 0.55, xc: 0.30}
  - name: stabilator
    role: htail
    symmetric: true
    sections:   # estimate: all-moving tail of 2.32 m^2 (S_h/S 0.17), 2.9 m span, LE 5.3 m aft of the nose
      - {le: [5.30, 0.0, 0.10], chord: 0.80, twist: 0.0, airfoil: naca0012, polars: [{file: ../airfoils/polars/naca0012_re6e6.csv, re: 6.0e6}]}
      - {le: [5.30, 1.45, 0.10], chord: 0.80, twist: 0.0, airfoil: naca0012, polars: [{file: ../airfoils/polars/naca0012_re6e6.csv, re: 6.0e6}]}
    panels: {chordwise: 4, spanwise: 8, spacing: cosine}
    controls:
      # estimate: an all-moving stabilator rotates every panel, so its hinge sits at the leading panel
      - {name: stabilator, eta: [0.0, 1.0], hinge: 0.01, gain: 1.0, sign_dup: 1}
  - name: fin
    role: vtail
    symmetric: false
    sections:   # estimate: 1.0 m^2 fin, root chord 1.1 m, tip chord 0.7 m, height 1.1 m
      - {le: [5.00, 0.0, 0.30], chord: 1.10, twist: 0.0, airfoil: naca0012, polars: [{file: ../airfoils/polars/naca0012_re6e6.csv, re: 6.0e6}]}
      - {le: [5.45, 0.0, 1.40], chord: 0.70, twist: 0.0, airfoil: naca0012, polars: [{file: ../airfoils/polars/naca0012_re6e6.csv, re: 6.0e6}]}
    panels: {chordwise: 4, spanwise: 6, spacing: cosine}
    controls:
      - {name: rudder, eta: [0.0, 1.0], hinge: 0.6, gain: 1.0, sign_dup: 1}   # estimate
bodies:
  - {name: fuselage, role: fuselage, length: 6.4, max_diameter: 1.15, nose_length: 1.2, tail_length: 3.6, position: [0.0, 0.0, 0.0], symmetric: false}
    # length [S32] Echo Super 6.4 m; diameter, nose and tail lengths estimate (cabin width ~1.1 m)
mass:
  mass: 450.0        # [S32] Echo Super MTOW (the P92-J's is a gap)
  cg: [1.95, 0.0, 0.30]   # estimate: as reference.cg
  inertia: {Ixx: 650.0, Iyy: 665.0, Izz: 1095.0, Ixz: 0.0}   # estimate: tecnam_p92j.yaml estimates.inertia_at_450kg
flight:
  mach: 0.088        # derived: 30 m/s / 340.3 m/s
  speed: 30.0        # estimate: approach to the stall manoeuvres (V_S ~ 20-24 m/s [S37])
  density: 1.190     # ISA at 300 m
  alpha: 4.0
  beta: 0.0
# polars: NeuralFoil tables (configs/airfoils/README.md); fidelity.airfoil {method: viscous_panel} computes them with the
# viscous panel code instead (sections without configured tables)
fidelity:
  aero: {method: lifting_line, control_point: quarter}
  airfoil: {method: table}
