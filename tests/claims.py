"""The claims the docs make, and what checks each (issue 30): ``tests/claims.yaml`` lists every figure or behaviour
README.md and docs/*.md state as holding, as the doc words it (``quote``), with either the test that asserts it
(``test``, a pytest node id, and ``bound``, what it asserts) or the command that measures it (``command``: measured,
not tested). ``tests/test_claims.py`` fails when a doc no longer says a quote, when a named test does not exist, or
when docs/testing.md's two generated tables ("Claims and their tests", "Measured, not tested") are not the list's
(``make docs``, or ``python tests/claims.py docs/testing.md``), so a doc, its test and the tables cannot drift.
"""
from __future__ import annotations

import ast
import sys
from dataclasses import dataclass
from pathlib import Path

import yaml

__all__ = ["BEGIN", "END", "MEASURED_BEGIN", "MEASURED_END", "LIST", "Claim", "load", "missing_tests", "render",
           "render_measured", "normalised", "table_in", "write"]

TESTS = Path(__file__).resolve().parent
LIST = TESTS / "claims.yaml"
BEGIN, END = "<!-- claims: generated from tests/claims.yaml (tests/claims.py) -->", "<!-- claims: end -->"
MEASURED_BEGIN = "<!-- measured claims: generated from tests/claims.yaml (tests/claims.py) -->"
MEASURED_END = "<!-- measured claims: end -->"
_TESTED, _MEASURED = {"doc", "quote", "test", "bound"}, {"doc", "quote", "command"}


@dataclass(frozen=True)
class Claim:
    doc: str            # the doc that states it, from the repository's root
    quote: str          # what it states, as written there (whitespace aside)
    test: str = ""      # tests/<file>::<test> (or ::<Class>::<test>) that asserts it; empty: measured, not tested
    bound: str = ""     # what the test asserts
    command: str = ""   # what measures it, when no test asserts it


def load(path: Path = LIST) -> list[Claim]:
    """The list's claims in its order; ValueError for an entry that is neither {doc, quote, test, bound} nor {doc,
    quote, command} of non-empty strings, or that repeats a quote of its doc.
    """
    claims, seen = [], set()
    for k, entry in enumerate(yaml.safe_load(path.read_text()) or []):
        keys = set(entry) if isinstance(entry, dict) else set()
        if keys not in (_TESTED, _MEASURED) or not all(isinstance(v, str) and v.strip() for v in entry.values()):
            raise ValueError(f"{path.name}, entry {k + 1}: needs doc, quote and either test and bound or command "
                             f"(non-empty strings), got {entry!r}")
        claim = Claim(**entry)
        if (claim.doc, normalised(claim.quote)) in seen:
            raise ValueError(f"{path.name}, entry {k + 1}: {claim.doc}'s {claim.quote!r} is listed twice")
        seen.add((claim.doc, normalised(claim.quote)))
        claims.append(claim)
    return claims


def _defined(path: Path) -> set[str]:
    """The test functions of one file, as node ids (``tests/f.py::test`` and ``tests/f.py::Class::test``)."""
    names = set()
    for node in ast.parse(path.read_text(), str(path)).body:
        functions = ast.FunctionDef | ast.AsyncFunctionDef
        if isinstance(node, ast.ClassDef):
            names |= {f"{node.name}::{f.name}" for f in node.body if isinstance(f, functions)}
        elif isinstance(node, functions):
            names.add(node.name)
    return {f"tests/{path.name}::{name}" for name in names}


def missing_tests(claims: list[Claim], tests: Path = TESTS) -> list[str]:
    """The claims' test ids that name no test function of ``tests`` (a renamed or removed test)."""
    defined = set().union(*(_defined(p) for p in tests.glob("test_*.py")))
    return sorted({c.test for c in claims if c.test and c.test not in defined})


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def render(claims: list[Claim]) -> str:
    """The markdown table of the tested claims, by doc, between BEGIN and END."""
    rows = [f"| {c.doc} | {_cell(c.quote)} | `{c.test}` | {_cell(c.bound)} |"
            for c in sorted((c for c in claims if c.test), key=lambda c: c.doc)]
    return "\n".join([BEGIN, "", "| doc | claim, as the doc states it | test | what the test asserts |",
                      "| --- | --- | --- | --- |", *rows, "", END])


def render_measured(claims: list[Claim]) -> str:
    """The markdown table of the measured claims, by doc, between MEASURED_BEGIN and MEASURED_END."""
    rows = [f"| {c.doc} | {_cell(c.quote)} | `{_cell(c.command)}` |"
            for c in sorted((c for c in claims if not c.test), key=lambda c: c.doc)]
    return "\n".join([MEASURED_BEGIN, "", "| doc | claim, as the doc states it | measured by |", "| --- | --- | --- |",
                      *rows, "", MEASURED_END])


def normalised(text: str) -> str:
    """Whitespace collapsed: a quote may wrap across lines in its doc."""
    return " ".join(text.split())


def table_in(doc: Path, begin: str = BEGIN, end: str = END) -> str:
    """The generated block of ``doc`` (``begin`` to ``end``); ValueError if it has none."""
    text = doc.read_text()
    if begin not in text or end not in text:
        raise ValueError(f"{doc} has no generated claims table ({begin} ... {end})")
    return text[text.index(begin):text.index(end) + len(end)]


def write(doc: Path, path: Path = LIST) -> None:
    """Replace ``doc``'s two generated blocks with the tables of the list."""
    claims = load(path)
    doc.write_text(doc.read_text().replace(table_in(doc), render(claims)))
    doc.write_text(doc.read_text().replace(table_in(doc, MEASURED_BEGIN, MEASURED_END), render_measured(claims)))


if __name__ == "__main__":
    write(Path(sys.argv[1]))
