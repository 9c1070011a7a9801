"""A `derive sim --record` file for playback (format "ade-sim-record/1", docs/sim.md): read, checked,
and sampled at any time.

Only what the view plays is checked: the format tag, t_s (N increasing times, s) and, per arm, q_rad
(N rows of 4 finite angles, rad, the document's theta). Every problem is a ValueError naming the file
and the field, so `derive view --play FILE` stops with one line.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

FORMAT = "ade-sim-record/1"


@dataclass(frozen=True)
class Record:
    """t_s (N,) increasing, s; q_rad {arm: (N, 4) rad}; the scenario's name."""

    t_s: np.ndarray
    q_rad: dict[str, np.ndarray]
    scenario: str

    @property
    def duration_s(self) -> float:
        return float(self.t_s[-1] - self.t_s[0])

    def at(self, t: float) -> dict[str, np.ndarray]:
        """Each arm's q (4,) rad at time ``t`` (s; clamped to the record): the last sample at or before t
        (the record holds a control cycle's state until the next sample)."""
        k = int(np.searchsorted(self.t_s, float(t), side="right")) - 1
        k = min(max(k, 0), len(self.t_s) - 1)
        return {a: q[k].copy() for a, q in self.q_rad.items()}


def _array(value: object, shape: tuple[int, ...], where: str) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: expected numbers") from None
    if a.ndim != len(shape) or any(s not in (-1, n) for s, n in zip(shape, a.shape)):
        raise ValueError(f"{where}: expected shape {tuple('N' if s == -1 else s for s in shape)}, got {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{where}: not all finite")
    return a


def parse(data: object, name: str) -> Record:
    """The record of the decoded JSON ``data`` (``name``: the file, for messages)."""
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        got = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise ValueError(f"{name}: not a derive sim record (format {got!r}, expected {FORMAT!r})")
    t = _array(data.get("t_s"), (-1,), f"{name}: t_s")
    if len(t) < 1 or (len(t) > 1 and not np.all(np.diff(t) > 0)):
        raise ValueError(f"{name}: t_s must hold at least one sample, in increasing order")
    arms = data.get("arms")
    if not isinstance(arms, dict) or not arms or not set(arms) <= {"left", "right"}:
        raise ValueError(f"{name}: arms must map 'left' and/or 'right' to their samples")
    q = {}
    for arm, rec in sorted(arms.items()):
        if not isinstance(rec, dict):
            raise ValueError(f"{name}: arms.{arm}: expected an object")
        q[arm] = _array(rec.get("q_rad"), (len(t), 4), f"{name}: arms.{arm}.q_rad")
    return Record(t_s=t, q_rad=q, scenario=str(data.get("scenario", "")))


def load(path: str | Path) -> Record:
    """Read and check the record file ``path``."""
    from derive.numeric.inputs import read_text_file

    text = read_text_file(str(path))
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: invalid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}") from None
    return parse(data, str(path))
