"""The docs' claims and what checks them (tests/claims.py, tests/claims.yaml): each quote is still what its doc says,
each named test exists, and docs/testing.md's tables are the ones the list generates.
"""
from __future__ import annotations

from pathlib import Path

import pytest
from claims import (
    BEGIN,
    END,
    MEASURED_BEGIN,
    MEASURED_END,
    load,
    missing_tests,
    normalised,
    render,
    render_measured,
    table_in,
)

ROOT = Path(__file__).resolve().parents[1]


def doc_text(name: str) -> str:
    """``name``'s text (from the repository's root) without the generated tables' copies of the quotes."""
    doc = ROOT / name
    assert doc.is_file(), f"no {name}"
    text = doc.read_text()
    for begin, end in ((BEGIN, END), (MEASURED_BEGIN, MEASURED_END)):
        text = text.replace(table_in(doc, begin, end), "") if begin in text else text
    return normalised(text)


def test_every_claim_is_still_what_its_doc_says_and_names_a_test_that_exists():
    claims = load()
    docs = {c.doc for c in claims}
    # every doc that states figures is swept (the interface reference and the changelog are generated or history)
    assert docs == {"README.md"} | {f"docs/{p.name}" for p in (ROOT / "docs").glob("*.md")} - \
        {"docs/interfaces.md", "docs/CHANGELOG.md"}, docs
    texts = {doc: doc_text(doc) for doc in docs}
    stale = [f"{c.doc}: {c.quote!r}" for c in claims if normalised(c.quote) not in texts[c.doc]]
    assert not stale, "the docs no longer say (update the doc or tests/claims.yaml, and the test):\n" + "\n".join(stale)
    assert not missing_tests(claims), f"tests/claims.yaml names tests that do not exist: {missing_tests(claims)}"


def test_the_claims_tables_are_generated_from_the_list():
    testing, claims = ROOT / "docs" / "testing.md", load()
    assert table_in(testing) == render(claims), "run `make docs`"
    assert table_in(testing, MEASURED_BEGIN, MEASURED_END) == render_measured(claims), "run `make docs`"


def test_a_malformed_or_repeated_claim_and_a_missing_test_are_refused(tmp_path):
    listed = tmp_path / "claims.yaml"
    listed.write_text("- {doc: README.md, quote: a, test: tests/test_x.py::test_y}\n")
    with pytest.raises(ValueError, match="entry 1: needs doc, quote and either test and bound or command"):
        load(listed)
    listed.write_text("- {doc: README.md, quote: a  b, command: make bench}\n- {doc: README.md, quote: a b, "
                      "command: make demo}\n")
    with pytest.raises(ValueError, match="entry 2: README.md's 'a b' is listed twice"):
        load(listed)
    (tmp_path / "test_x.py").write_text("def test_y():\n    pass\nclass TestZ:\n    def test_w(self):\n        pass\n")
    listed.write_text("- {doc: R.md, quote: a, test: tests/test_x.py::test_y, bound: b}\n"
                      "- {doc: R.md, quote: c, test: tests/test_x.py::TestZ::test_w, bound: b}\n"
                      "- {doc: R.md, quote: d, test: tests/test_x.py::test_gone, bound: b}\n")
    assert missing_tests(load(listed), tmp_path) == ["tests/test_x.py::test_gone"]
