"""Reading a campaign of static sensor readings from CSV (docs/identify.md, "CSV format").

Header, exactly: ``arm,q1_deg,q2_deg,q3_deg,q4_deg,m1_raw,m2_raw,m3_raw,m4_raw``. Angles in degrees,
the document's theta convention (the DH joint angles of docs/conventions.md, not sensor angles);
torques in raw torque-sensor units. An empty torque cell is a missing reading (the document's "???").
Every problem raises ValueError("FILE:LINE: ...") with the 1-based line of the file.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from derive.numeric.inputs import finite_number
from derive.model.parse import ARMS, ArmModel

HEADER = ("arm", "q1_deg", "q2_deg", "q3_deg", "q4_deg", "m1_raw", "m2_raw", "m3_raw", "m4_raw")
#: Angles this far (deg) outside a joint's limits are rejected (the document's poses sit on them).
LIMIT_SLACK_DEG = 1e-6


@dataclass(frozen=True)
class Readings:
    """One arm's static readings: q (N, 4) rad, raw (N, 4) sensor units (NaN = missing), and the
    1-based file line of each row."""

    arm: str
    q: np.ndarray
    raw: np.ndarray
    lines: tuple[int, ...]
    source: str

    @property
    def count(self) -> int:
        """Number of torque readings present (cells that are not missing)."""
        return int(np.sum(~np.isnan(self.raw)))


def _number(cell: str, where: str, column: str, allow_empty: bool) -> float:
    text = cell.strip()
    if text == "" and allow_empty:
        return math.nan
    return finite_number(cell, f"{where}: {column}")


def _check_limits(q_deg: list[float], model: ArmModel, where: str) -> None:
    for i, v in enumerate(q_deg):
        lo, hi = math.degrees(model.q_min[i]), math.degrees(model.q_max[i])
        if not lo - LIMIT_SLACK_DEG <= v <= hi + LIMIT_SLACK_DEG:
            raise ValueError(f"{where}: q{i + 1}_deg = {v} is outside the joint limits [{lo:.6g}, {hi:.6g}] deg")


def parse_readings(text: str, source: str, models: dict[str, ArmModel], arm: str | None = None,
                   check_limits: bool = True) -> Readings:
    """Parse CSV ``text`` (named ``source`` in errors). ``models`` gives each arm's limits; ``arm``
    selects the rows of one arm (default: the file must hold one arm only). ``check_limits=False``
    accepts angles outside the joint limits (the document's own poses put theta4 at -80 deg, beyond
    its printed elbow limit of -43 deg)."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows or all(not any(c.strip() for c in r) for r in rows):
        raise ValueError(f"{source}:1: empty file (expected the header {','.join(HEADER)})")
    header = tuple(c.strip() for c in rows[0])
    if header != HEADER:
        missing = [h for h in HEADER if h not in header]
        detail = f"missing column(s) {', '.join(missing)}" if missing else f"columns {list(header)}"
        raise ValueError(f"{source}:1: bad header: {detail}; expected exactly {','.join(HEADER)}")
    q, raw, lines, arms = [], [], [], set()
    for n, row in enumerate(rows[1:], start=2):
        if not any(c.strip() for c in row):
            continue
        where = f"{source}:{n}"
        if len(row) != len(HEADER):
            raise ValueError(f"{where}: expected {len(HEADER)} cells, got {len(row)}")
        name = row[0].strip()
        if name not in ARMS:
            raise ValueError(f"{where}: unknown arm {name!r} (expected one of {', '.join(ARMS)})")
        if arm is not None and name != arm:
            continue
        angles = [_number(c, where, HEADER[1 + i], False) for i, c in enumerate(row[1:5])]
        if check_limits:
            _check_limits(angles, models[name], where)
        q.append(np.radians(angles))
        raw.append([_number(c, where, HEADER[5 + i], True) for i, c in enumerate(row[5:9])])
        lines.append(n)
        arms.add(name)
    if not lines:
        raise ValueError(f"{source}:{len(rows)}: no readings" + (f" for the {arm} arm" if arm else ""))
    if len(arms) > 1:
        raise ValueError(f"{source}:{lines[0]}: readings of both arms; choose one with --arm")
    return Readings(arms.pop(), np.array(q, float), np.array(raw, float), tuple(lines), source)


def read_readings(path: str | Path, models: dict[str, ArmModel], arm: str | None = None,
                  check_limits: bool = True) -> Readings:
    """Read the CSV file at ``path`` (see :func:`parse_readings`)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ValueError(f"{p}:1: cannot read: {exc.strerror}") from None
    return parse_readings(text, str(p), models, arm, check_limits)


def format_readings(arm: str, q_rad: np.ndarray, raw: np.ndarray) -> str:
    """CSV text for readings (the inverse of :func:`parse_readings`; NaN -> empty cell)."""
    out = [",".join(HEADER)]
    for qi, ri in zip(np.atleast_2d(q_rad), np.atleast_2d(raw)):
        cells = [repr(float(v)) for v in np.degrees(qi)] + ["" if np.isnan(v) else repr(float(v)) for v in ri]
        out.append(",".join([arm] + cells))
    return "\n".join(out) + "\n"
