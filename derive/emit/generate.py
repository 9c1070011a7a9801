"""Everything `derive all` writes into generated/, in one place so the staleness test can replay it.

Each generator takes the output root and returns the paths it wrote. Output must be deterministic:
sorted keys, fixed float formatting, no timestamps.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

Generator = Callable[[Path], list[Path]]


def generators() -> list[tuple[str, Generator]]:
    """(name, generator) in the order `derive all` runs them."""
    from derive import verify
    from derive.emit import codegen
    from derive.emit import ros, urdf

    return [("verification", verify.write_reports), ("c", codegen.write_c), ("urdf", urdf.write_urdf), ("ros", ros.write_ros)]


def generate_all(root: Path) -> dict[str, list[Path]]:
    """Run every generator into ``root`` (normally the repository's generated/)."""
    root.mkdir(parents=True, exist_ok=True)
    return {name: gen(root) for name, gen in generators()}


def sync_readme(root: Path) -> bool:
    """Rewrite the README's errata and findings blocks from ``root``/verification.json; True when changed."""
    import json

    from derive.emit.readme import findings_markdown, sync_block
    from derive.verify import errata_markdown

    items = json.loads((root / "verification.json").read_text(encoding="utf-8"))
    changed = sync_block("errata", errata_markdown(items))
    return sync_block("findings", findings_markdown(items)) or changed
