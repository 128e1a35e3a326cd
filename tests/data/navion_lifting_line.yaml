# Ryan/North American Navion on the lifting line, for the semi-empirical stage (tests/validation/
# test_navion_semi_empirical.py): the geometry of navion.yaml with section polars and an elevator.
# Polars: the shipped NeuralFoil NACA 4415 table stands in for the tip's NACA 6410 too (estimate);
# elevator: full span, hinge at 70 % chord (estimate: the SUAVE file gives no elevator geometry).
# Geometry: SUAVE "Navion.py" vehicle file (M. Clarke, 2021) as recorded in
# ../shared/reference/aircraft/navion.yaml (geometry_for_model, [S42]); x aft from the nose, z up.
# Reference values, cg and flight condition: Nelson, Flight Stability and Automatic Control, App. B
# (data from Teper 1969) [S40a][S40b]. Tip positions derived from the quoted LE sweep and dihedral.
name: navion_lifting_line
units: {length: m, mass: kg}
reference:
  area: 17.094        # [S40a] 184 ft^2
  chord: 1.7374       # [S40a] 5.7 ft
  span: 10.180        # [S40b] 33.4 ft
  cg: [2.285, 0.0, -0.1312]   # derived: x at 0.295 MAC [S40a] (MAC LE 1.772 m, MAC 1.74 m [S42]); z [S42]
surfaces:
  - name: wing
    role: wing
    symmetric: true
    sections:   # [S42]: root chord 2.1944, tip 1.185, LE sweep 2.996 deg, dihedral 7.5 deg, twist 2 -> -1 deg
      - {le: [1.6526, 0.0, -0.6007], chord: 2.1944, twist: 2.0, airfoil: naca4415, polars: [{file: ../../configs/airfoils/polars/naca4415_re3e6.csv, re: 3.0e6}]}
      - {le: [1.9187, 5.083, 0.0685], chord: 1.185, twist: -1.0, airfoil: naca6410, polars: [{file: ../../configs/airfoils/polars/naca4415_re3e6.csv, re: 3.0e6}]}
    panels: {chordwise: 8, spanwise: 24, spacing: cosine}
  - name: htail
    role: htail
    symmetric: true
    sections:   # [S42]: S 4 m^2, b 4 m, chords 1.2394 / 0.8304, LE sweep 6 deg
      - {le: [6.5452, 0.0, 0.2039], chord: 1.2394, twist: 0.0, airfoil: naca0012, polars: [{file: ../../configs/airfoils/polars/naca0012_re6e6.csv, re: 6.0e6}]}
      - {le: [6.7554, 2.0, 0.2039], chord: 0.8304, twist: 0.0, airfoil: naca0012, polars: [{file: ../../configs/airfoils/polars/naca0012_re6e6.csv, re: 6.0e6}]}
    panels: {chordwise: 6, spanwise: 10, spacing: cosine}
    controls:
      - {name: elevator, eta: [0.0, 1.0], hinge: 0.70, gain: 1.0, sign_dup: 1}   # estimate
  - name: vtail
    role: vtail
    symmetric: false
    sections:   # [S42]: span 1.4816, chords 1.2176 / 0.587, LE sweep 20 deg
      - {le: [7.1274, 0.0, 0.3038], chord: 1.2176, twist: 0.0, airfoil: naca0012, polars: [{file: ../../configs/airfoils/polars/naca0012_re6e6.csv, re: 6.0e6}]}
      - {le: [7.6667, 0.0, 1.7854], chord: 0.587, twist: 0.0, airfoil: naca0012, polars: [{file: ../../configs/airfoils/polars/naca0012_re6e6.csv, re: 6.0e6}]}
    panels: {chordwise: 6, spanwise: 8, spacing: cosine}
bodies:
  - {name: fuselage, role: fuselage, length: 8.35, max_diameter: 1.412, nose_length: 1.5, tail_length: 4.5, position: [0.0, 0.0, 0.0], symmetric: false}
    # [S42] length 8.35 m; diameter: equal-area circle of 1.22 x 1.634 m; nose and tail lengths estimate
mass:
  mass: 1247.4        # [S40b]
  cg: [2.285, 0.0, -0.1312]
  inertia: {Ixx: 1420.9, Iyy: 4067.5, Izz: 4786.0, Ixz: 0.0}   # [S40b]
flight: {mach: 0.158, speed: 53.645, density: 1.2250, alpha: 0.0, beta: 0.0}   # [S40a] 176 ft/s, sea level
fidelity:
  aero: {method: lifting_line, control_point: three_quarter}   # AR 6: Weissinger-type points
  semi_empirical: {tail_dynamic_pressure_ratio: 0.9}   # [S42] SUAVE htail dynamic_pressure_ratio
