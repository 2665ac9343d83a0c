"""The docs' claims and their tests (tests/claims.py): each claim marker's quote is still what its doc says, and
docs/testing.md's table is the one the markers generate.
"""
from __future__ import annotations

from pathlib import Path

import pytest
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


def test_a_claim_the_table_would_miss_is_refused(tmp_path):
    case = tmp_path / "test_elsewhere.py"
    case.write_text('import pytest\npytestmark = pytest.mark.claim("README.md", "a", "b")\n')
    with pytest.raises(ValueError, match="not on a test function's decorators"):
        collect(tmp_path)
    case.write_text('import pytest\nQ = "a"\n@pytest.mark.claim("README.md", Q, "b")\ndef test_x():\n    pass\n')
    with pytest.raises(ValueError, match="test_x: claim\\(doc, quote, bound\\) takes literal strings"):
        collect(tmp_path)
    case.write_text('import pytest\nclass TestA:\n    @pytest.mark.claim("R.md", "a", "b")\n'
                    '    def test_y(self):\n        pass\n')
    assert [c.test for c in collect(tmp_path)] == ["tests/test_elsewhere.py::TestA::test_y"]
