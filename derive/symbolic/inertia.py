"""Inertia tensors of the model's bodies under a reading of the printed data, and the lumped links.

The document prints, per body, a mass, a COM and six inertia numbers "relative to the same frames".
Two things are not stated: the reference point (the COM, or the frame origin) and the sign of a
printed product (the tensor entry I_xy = -integral(x y dm), or +integral(x y dm) as CAD tools print).
A *reading* is the pair (reference, products); the model data declare theirs in [inertia]
(ArmModel.inertia_reference / inertia_products), and the verification (derive all) checks the declared reading
against the evidence (mass.inertia_reference). Everything downstream (URDF, dynamics, C) goes
through :func:`about_com` / :func:`about_origin`, so it follows the declared reading.

Tensors are 3x3 NumPy arrays in kg*m^2, expressed in the body's own frame (Body.frame).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from derive.model.parse import INERTIA_PRODUCTS, INERTIA_REFERENCES, ArmModel, Body


class Reading(NamedTuple):
    """How the printed inertia numbers are read: reference point and product sign."""

    reference: str  # "com" | "frame_origin"
    products: str   # "tensor" | "integral"


READINGS = tuple(Reading(r, p) for r in INERTIA_REFERENCES for p in INERTIA_PRODUCTS)


def declared(model: ArmModel) -> Reading:
    """The reading the model data declare."""
    return Reading(model.inertia_reference, model.inertia_products)


def parallel_axis(mass: float, c: np.ndarray) -> np.ndarray:
    """m (|c|^2 E - c c^T): the inertia of a point mass ``mass`` (kg) at ``c`` (m) about the origin."""
    c = np.asarray(c, dtype=float)
    return mass * (np.dot(c, c) * np.eye(3) - np.outer(c, c))


def printed_tensor(body: Body, products: str) -> np.ndarray:
    """The printed numbers as a tensor: off-diagonal entries negated when products are +integral(xy dm)."""
    t = np.array(body.inertia, dtype=float)
    if products == "integral":
        t = 2.0 * np.diag(np.diag(t)) - t
    return t


def about_com(body: Body, reading: Reading) -> np.ndarray:
    """Inertia tensor about the body's COM (kg*m^2, body frame axes) under ``reading``."""
    t = printed_tensor(body, reading.products)
    return t - parallel_axis(body.mass, body.com) if reading.reference == "frame_origin" else t


def about_origin(body: Body, reading: Reading) -> np.ndarray:
    """Inertia tensor about the origin of the body's frame (kg*m^2) under ``reading``."""
    t = printed_tensor(body, reading.products)
    return t if reading.reference == "frame_origin" else t + parallel_axis(body.mass, body.com)


def com_tensor(model: ArmModel, name: str) -> np.ndarray:
    """Body ``name``'s inertia about its COM under the model's declared reading."""
    return about_com(model.bodies[name], declared(model))


def origin_tensor(model: ArmModel, name: str) -> np.ndarray:
    """Body ``name``'s inertia about its frame origin under the model's declared reading."""
    return about_origin(model.bodies[name], declared(model))


def physical(tensor: np.ndarray) -> tuple[float, float]:
    """(smallest principal moment, smallest triangle margin min(Ia + Ib - Ic)) of a COM tensor:
    both are >= 0 for a real rigid body."""
    ev = np.linalg.eigvalsh(0.5 * (tensor + tensor.T))
    return float(ev[0]), float(ev[0] + ev[1] - ev[2])


def link_bodies(model: ArmModel) -> tuple[str, ...]:
    """The bodies carried by links 1..4: the gravity links (pan, tilt, roll, forearm with gripper).
    The fingers are part of link 4's measured block; the dynamics, the URDF and the C share this."""
    return tuple(model.gravity_links)
