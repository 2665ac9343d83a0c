"""The docs' claims and their tests (tests/claims.py): each claim marker's quote is still what its doc says, and
docs/testing.md's table is the one the markers generate.
"""
from __future__ import annotations

from pathlib import Path

from claims import BEGIN, collect, normalised, render, table_in

ROOT = Path(__file__).resolve().parents[1]


def test_every_claim_is_still_what_its_doc_says():
    claims = collect()
    assert len(claims) >= 20, len(claims)
    for claim in claims:
        doc = ROOT / claim.doc
        assert doc.is_file(), f"{claim.test}: no {claim.doc}"
        text = doc.read_text()
        text = text.replace(table_in(doc), "") if BEGIN in text else text   # not the table's own copy of it
        assert normalised(claim.quote) in normalised(text), (
            f"{claim.test}: {claim.doc} no longer says {claim.quote!r}: update the doc or the claim (and its test)")


def test_the_claims_table_is_generated_from_the_markers():
    assert table_in(ROOT / "docs" / "testing.md") == render(collect()), "run `make docs`"
