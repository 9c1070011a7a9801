"""A picture of both arms at a few postures, drawn offscreen with Matplotlib from the two-arm URDF's
mounting (derive.emit.urdf.MOUNT_Y_M) and derive's own kinematics (frame origins 0..4, tool, fingers).

    .venv/bin/python -m derive.emit.figure docs/arms.png
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from derive.emit.urdf import MOUNT_Y_M
from derive.numeric import api
from derive.symbolic import kinematics as kin

#: (title, left q, right q) in rad; the right arm's posture is the mirror of the left's (joint signs).
POSTURES = (
    ("hanging (q = 0)", (0.0, 0.0, 0.0, 0.0)),
    ("elbow bent 80 deg", (0.0, 0.3, 0.0, 1.3962634015954636)),
    ("reaching forward", (0.4, 1.4, -0.5, 0.8)),
)


def _chain_points(q: np.ndarray, arm: str) -> np.ndarray:
    """Frame origins 0..4 and the tool origin in the body frame (m), shape (6, 3)."""
    frames = [np.eye(4)] + [api.compile_matrix(t, kin.Q, arm)(*q) for t in kin.base_transforms(arm)]
    pts = [f[:3, 3] for f in frames] + [api.where(q, arm)[:3, 3]]
    return np.array(pts) + np.array([0.0, MOUNT_Y_M if arm == "left" else -MOUNT_Y_M, 0.0])


def render(path: Path) -> Path:
    """Write the PNG (three postures, both arms, isometric views)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from derive.symbolic.arms import mirror_map

    signs = np.array(mirror_map().joint_signs, dtype=float)
    fig = plt.figure(figsize=(12, 4.4), dpi=100)
    for k, (title, q) in enumerate(POSTURES):
        ax = fig.add_subplot(1, len(POSTURES), k + 1, projection="3d")
        for arm, colour, qa in (("left", "tab:blue", np.array(q)), ("right", "tab:red", signs * np.array(q))):
            p = _chain_points(qa, arm)
            ax.plot(p[:, 0], p[:, 1], p[:, 2], "-o", color=colour, lw=3, ms=4, label=arm)
        ax.plot([0, 0], [-MOUNT_Y_M, MOUNT_Y_M], [0, 0], "k-", lw=5)
        ax.set_title(title)
        ax.set_xlim(-0.6, 0.6), ax.set_ylim(-0.6, 0.6), ax.set_zlim(-0.7, 0.5)
        ax.set_xlabel("x (m)"), ax.set_ylabel("y (m)"), ax.set_zlabel("z (m)")
        ax.view_init(elev=18, azim=-60)
        if k == 0:
            ax.legend(loc="upper left")
    fig.suptitle("ADE arms on the common body frame (frame origins 0-4 and the tool origin)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


if __name__ == "__main__":
    print(render(Path(sys.argv[1] if len(sys.argv) > 1 else "docs/arms.png")))
