"""Reading a campaign of static sensor readings from CSV (docs/identify.md, "CSV format").

Header, exactly: ``arm,q1_deg,q2_deg,q3_deg,q4_deg,m1_raw,m2_raw,m3_raw,m4_raw``. Angles in degrees,
the document's theta convention (the DH joint angles of docs/conventions.md, not sensor angles);
torques in raw torque-sensor units. An empty torque cell is a missing reading (the document's "???").
Every problem of a line raises ValueError("FILE:LINE: ...") with the 1-based line of the file; a
problem of the whole file (missing, a folder, empty, no readings) ValueError("FILE: ...").
"""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from derive.model.checks import MAX_SENSOR_TORQUE_NM
from derive.model.parse import ARMS, ArmModel
from derive.numeric.inputs import NUMBER, finite_number, read_text_file

HEADER = ("arm", "q1_deg", "q2_deg", "q3_deg", "q4_deg", "m1_raw", "m2_raw", "m3_raw", "m4_raw")
#: Angles this far (deg) outside a joint's limits are rejected (the document's poses sit on them).
LIMIT_SLACK_DEG = 1e-6
#: Largest |angle| (deg) accepted with check_limits=False (--allow-outside-limits): one turn.
MAX_ANGLE_DEG = 360.0
#: Largest |reading| accepted, as a torque (raw units times the model's scale, N*m).
MAX_READING_NM = MAX_SENSOR_TORQUE_NM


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
    text = cell.strip(" \t")
    if text == "" and allow_empty:
        return math.nan
    return finite_number(cell, f"{where}: {column}")


_CELL = rf"[ \t]*{NUMBER.pattern}[ \t]*"
#: The 8 number cells of a row joined by commas, when every one is well formed (the fast path of
#: parse_readings: one match per row; any other row goes cell by cell, for the message).
_GOOD_CELLS = re.compile(rf"(?:{_CELL},){{4}}(?:(?:{_CELL})?,){{3}}(?:{_CELL})?")


def _check_limits(q_deg: list[float], model: ArmModel, where: str, check_limits: bool) -> None:
    for i, v in enumerate(q_deg):
        lo, hi = math.degrees(model.q_min[i]), math.degrees(model.q_max[i])
        if check_limits and not lo - LIMIT_SLACK_DEG <= v <= hi + LIMIT_SLACK_DEG:
            raise ValueError(f"{where}: q{i + 1}_deg = {v} is outside the joint limits [{lo:.6g}, {hi:.6g}] deg")
        if abs(v) > MAX_ANGLE_DEG:
            raise ValueError(f"{where}: q{i + 1}_deg = {v:g} is beyond one turn (+-{MAX_ANGLE_DEG:g} deg), "
                             "even with --allow-outside-limits")


def _check_readings(raw: list[float], model: ArmModel, where: str) -> None:
    for i, (v, k) in enumerate(zip(raw, model.torque_nm_per_unit)):
        if abs(v * k) > MAX_READING_NM:
            raise ValueError(f"{where}: m{i + 1}_raw = {v:g} units is {v * k:.3g} N*m with the model's scale "
                             f"{k:g} N*m/unit, beyond +-{MAX_READING_NM:g} N*m: not a static torque of this arm")


def _check_values(q_deg: np.ndarray, raw: np.ndarray, lines: list[int], model: ArmModel, source: str,
                  check_limits: bool) -> None:
    """The angle and reading checks of every row at once; the first row (in the file) that fails
    any of them is reported as :func:`_check_limits` / :func:`_check_readings` word it."""
    lo = np.degrees(model.q_min) - LIMIT_SLACK_DEG
    hi = np.degrees(model.q_max) + LIMIT_SLACK_DEG
    bad = np.abs(q_deg) > MAX_ANGLE_DEG
    if check_limits:
        bad |= (q_deg < lo) | (q_deg > hi)
    with np.errstate(invalid="ignore"):  # NaN (a missing reading) compares False
        rows = bad.any(axis=1) | (np.abs(raw * np.array(model.torque_nm_per_unit)) > MAX_READING_NM).any(axis=1)
    if rows.any():
        k = int(np.argmax(rows))
        where = f"{source}:{lines[k]}"
        _check_limits(q_deg[k].tolist(), model, where, check_limits)
        _check_readings(raw[k].tolist(), model, where)


def _rows(text: str, source: str):  # type: ignore[no-untyped-def]
    """(1-based first line, cells) of every CSV record of ``text``; a malformed record (a cell longer
    than the csv module's field limit, a NUL byte, an unterminated quote) is a ValueError naming its line."""
    reader = csv.reader(io.StringIO(text), strict=True)
    line = 1
    while True:
        try:
            row = next(reader)
        except StopIteration:
            return
        except csv.Error as exc:
            detail = str(exc)
            if "field larger than field limit" in detail:
                detail = f"a cell longer than {csv.field_size_limit()} characters"
            raise ValueError(f"{source}:{line}: malformed CSV: {detail}") from None
        yield line, row
        line = reader.line_num + 1


def parse_readings(text: str, source: str, models: dict[str, ArmModel], arm: str | None = None,
                   check_limits: bool = True) -> Readings:
    """Parse CSV ``text`` (named ``source`` in errors). ``models`` gives each arm's limits; ``arm``
    selects the rows of one arm (default: the file must hold one arm only). ``check_limits=False``
    accepts angles outside the joint limits (the document's own poses put theta4 at -80 deg, beyond
    its printed elbow limit of -43 deg), up to one turn. The first malformed row is reported, else the
    first row with an angle or a reading out of range."""
    if text.startswith("\ufeff"):  # a UTF-8 byte-order mark (spreadsheet exports write one)
        text = text[1:]
    records = _rows(text, source)
    header_line, header = next(((n, r) for n, r in records if any(c.strip() for c in r)), (0, None))
    if header is None:
        raise ValueError(f"{source}: empty file (expected the header {','.join(HEADER)})")
    header = tuple(c.strip() for c in header)
    if header != HEADER:
        missing = [h for h in HEADER if h not in header]
        detail = f"missing column(s) {', '.join(missing)}" if missing else f"columns {list(header)}"
        if len(header) == 1 and any(sep in header[0] for sep in ";\t"):
            detail += " (the cells must be separated by commas)"
        raise ValueError(f"{source}:{header_line}: bad header: {detail}; expected exactly {','.join(HEADER)}")
    q_deg, raw, lines, arms = [], [], [], set()
    nan = math.nan
    for n, row in records:
        if not any(c.strip() for c in row):
            continue
        if len(row) != len(HEADER):
            raise ValueError(f"{source}:{n}: expected {len(HEADER)} cells, got {len(row)}")
        name = row[0].strip()
        if name not in ARMS:
            raise ValueError(f"{source}:{n}: unknown arm {name[:40]!r} (expected one of {', '.join(ARMS)})")
        if arm is not None and name != arm:
            continue
        joined = ",".join(row[1:])
        fast = len(joined) < 400 and _GOOD_CELLS.fullmatch(joined) is not None
        if fast:
            angles = [float(c) for c in row[1:5]]
            values = [float(c) if c.strip(" \t") else nan for c in row[5:9]]
            fast = all(map(math.isfinite, angles)) and not any(map(math.isinf, values))  # 1e999 overflows
        if not fast:  # cell by cell, for the message
            where = f"{source}:{n}"
            angles = [_number(c, where, HEADER[1 + i], False) for i, c in enumerate(row[1:5])]
            values = [_number(c, where, HEADER[5 + i], True) for i, c in enumerate(row[5:9])]
        q_deg.append(angles)
        raw.append(values)
        lines.append(n)
        arms.add(name)
    if not lines:
        raise ValueError(f"{source}: no readings" + (f" for the {arm} arm" if arm else " (only the header)"))
    if len(arms) > 1:
        raise ValueError(f"{source}:{lines[0]}: readings of both arms; choose one with --arm")
    which = arms.pop()
    q_deg_a, raw_a = np.array(q_deg, float), np.array(raw, float)
    _check_values(q_deg_a, raw_a, lines, models[which], source, check_limits)
    return Readings(which, np.radians(q_deg_a), raw_a, tuple(lines), source)


def read_readings(path: str | Path, models: dict[str, ArmModel], arm: str | None = None,
                  check_limits: bool = True) -> Readings:
    """Read the CSV file at ``path`` (see :func:`parse_readings`)."""
    return parse_readings(read_text_file(str(path)), str(path), models, arm, check_limits)


def format_readings(arm: str, q_rad: np.ndarray, raw: np.ndarray) -> str:
    """CSV text for readings (the inverse of :func:`parse_readings`; NaN -> empty cell)."""
    out = [",".join(HEADER)]
    for qi, ri in zip(np.atleast_2d(q_rad), np.atleast_2d(raw)):
        cells = [repr(float(v)) for v in np.degrees(qi)] + ["" if np.isnan(v) else repr(float(v)) for v in ri]
        out.append(",".join([arm] + cells))
    return "\n".join(out) + "\n"
