"""The SymPy symbols of the model and their numeric values for one arm.

Every model number appears in the symbolic expressions as a named symbol, so that generated code
can give each one a named constant and the verification can compare with the document's letters.
"""

from __future__ import annotations

import sympy as sp

from derive.model.parse import DISTANCE_NAMES, FIXED_FRAMES, ArmModel

#: Joint angles q = (theta1 pan, theta2 tilt, theta3 roll, theta4 elbow), document DH convention, rad.
Q = sp.symbols("theta1:5", real=True)
#: Finger joint angles (upper, lower), rad.
QG = sp.symbols("theta_GU theta_GD", real=True)
#: Point payload at the tool origin, kg.
PAYLOAD = sp.Symbol("m_payload", real=True)
#: Gravity magnitude, m/s^2.
G = sp.Symbol("g", positive=True)

DISTANCES = {n: sp.Symbol(n, real=True) for n in DISTANCE_NAMES}
#: Origins of the frames fixed to link 4, in frame 4 (m): x, y, z symbols per frame.
FRAME_ORIGIN = {f: sp.symbols(f"{f}_x {f}_y {f}_z", real=True) for f in FIXED_FRAMES}
LINK_NAMES = ("pan", "tilt", "roll", "forearm")
#: Mass (kg) and COM in its link frame (m) of the four moving links that gravity acts on.
MASS = {n: sp.Symbol(f"m_{n}", positive=True) for n in LINK_NAMES}
COM = {n: sp.symbols(f"c_{n}_x c_{n}_y c_{n}_z", real=True) for n in LINK_NAMES}


def model_symbols() -> list[sp.Symbol]:
    """All model-number symbols, in a fixed order (distances, frame origins, masses, COMs, g)."""
    out: list[sp.Symbol] = list(DISTANCES.values())
    for f in FIXED_FRAMES:
        out += FRAME_ORIGIN[f]
    for n in LINK_NAMES:
        out += [MASS[n], *COM[n]]
    return out + [G]


def parameter_values(model: ArmModel) -> dict[sp.Symbol, float]:
    """Numeric value of every model symbol for ``model`` (SI units)."""
    values: dict[sp.Symbol, float] = {DISTANCES[k]: v for k, v in model.distances.items()}
    for f in FIXED_FRAMES:
        values.update(zip(FRAME_ORIGIN[f], model.frames[f].origin))
    for n, body_name in zip(LINK_NAMES, model.gravity_links):
        body = model.bodies[body_name]
        values[MASS[n]] = body.mass
        values.update(zip(COM[n], body.com))
    values[G] = model.gravity_g
    return values
