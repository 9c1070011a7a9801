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
    import json

    from derive.emit.readme import README, block, findings_markdown
    from derive.verify import errata_markdown

    items = json.loads((REPO / "generated" / "verification.json").read_text(encoding="utf-8"))
    text = README.read_text(encoding="utf-8")
    assert block(text, "errata").strip() == errata_markdown(items).strip(), "README errata stale: run make all"
    assert block(text, "findings").strip() == findings_markdown(items).strip(), "README findings stale: run make all"
