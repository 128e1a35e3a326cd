"""Bodies as cruciform flat lifting plates for the vortex lattice.

A body of revolution (radius R = max_diameter/2 over its constant section, tapering linearly to zero
over nose_length and tail_length) is represented, as in the Georgia Tech AVL model of the TBW
(surfaces Fuselage_H and Fuselage_V) and VSPAERO's thin-surface bodies, by two flat plates through its
axis: a horizontal one whose chord at lateral station y is the body's length where r(x) >= |y|, and a
vertical one likewise in z. The plates carry the body's lift and side force; their contribution is
reported separately. A symmetric body (a pair of pods) gives mirrored plates.
"""
from __future__ import annotations

import numpy as np

from .surface import SurfaceGeometry

MIN_TIP_CHORD_FRACTION = 0.02  # plates end in a short chord where nose and tail tapers meet
PLATE_CHORDWISE, PLATE_SPANWISE = 8, 3  # panels of each plate (spanwise: per side of the axis)


def body_plates(body, chordwise: int = PLATE_CHORDWISE, spanwise: int = PLATE_SPANWISE) -> list[SurfaceGeometry]:
    """Horizontal and vertical plates of a body (SI body from the config)."""
    x0, y0, z0 = body.position
    R, L = body.max_diameter / 2, body.length
    tip_chord = max(L - body.nose_length - body.tail_length, MIN_TIP_CHORD_FRACTION * L)
    tip_x = x0 + min(body.nose_length, L - tip_chord)
    plates = []
    horizontal_centre = body.symmetric or abs(y0) > 1e-9
    if horizontal_centre:
        # Off the plane of symmetry: the plate spans y0 - R .. y0 + R, so it is described whole.
        le = np.array([[tip_x, y0 - R, z0], [x0, y0, z0], [tip_x, y0 + R, z0]])
        chord = np.array([tip_chord, L, tip_chord])
        plates.append(SurfaceGeometry(name=f"{body.name}:h", role="body", symmetric=body.symmetric, le=le,
                                      chord=chord, twist=np.zeros(3), chordwise=chordwise, spanwise=2 * spanwise,
                                      spacing="uniform"))
    else:
        le = np.array([[x0, 0.0, z0], [tip_x, R, z0]])
        plates.append(SurfaceGeometry(name=f"{body.name}:h", role="body", symmetric=True, le=le,
                                      chord=np.array([L, tip_chord]), twist=np.zeros(2), chordwise=chordwise,
                                      spanwise=spanwise, spacing="uniform"))
    le_v = np.array([[tip_x, y0, z0 - R], [x0, y0, z0], [tip_x, y0, z0 + R]])
    plates.append(SurfaceGeometry(name=f"{body.name}:v", role="body", symmetric=body.symmetric, le=le_v,
                                  chord=np.array([tip_chord, L, tip_chord]), twist=np.zeros(3),
                                  chordwise=chordwise, spanwise=2 * spanwise, spacing="uniform"))
    return plates
