"""generated/ is committed and byte-reproducible: a fresh `derive all` into a temp dir gives the same bytes."""

from pathlib import Path

from derive.emit.generate import generate_all
from derive.native.resources import is_build_product

REPO = Path(__file__).resolve().parent.parent


def test_generated_is_fresh(tmp_path):
    generate_all(tmp_path)
    fresh = {p.relative_to(tmp_path) for p in tmp_path.rglob("*") if p.is_file()}
    committed = {p.relative_to(REPO / "generated") for p in (REPO / "generated").rglob("*")
                 if p.is_file() and not is_build_product(p, REPO / "generated")}  # e.g. make -C generated/c
    assert fresh == committed, f"missing: {sorted(fresh - committed)}, extra: {sorted(committed - fresh)}"
    stale = [str(p) for p in sorted(fresh) if (tmp_path / p).read_bytes() != (REPO / "generated" / p).read_bytes()]
    assert not stale, f"generated/ is stale (run `make all`): {stale}"


def test_readme_generated_blocks_match_report():
    """Every block `derive all` owns (README.md, docs/*.md) equals what the committed report gives."""
    import json

    from derive.emit.readme import block, home, owned_blocks

    items = json.loads((REPO / "generated" / "verification.json").read_text(encoding="utf-8"))
    for name, content in owned_blocks(items).items():
        text = home(name).read_text(encoding="utf-8")
        assert block(text, name).strip() == content.strip(), f"block '{name}' in {home(name).name} stale: run make all"
