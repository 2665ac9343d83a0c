"""The claims the docs make and the tests that assert them (issue 30): a test carries
``@pytest.mark.claim(doc, quote, bound)``: ``quote`` is the figure or behaviour as ``doc`` states it (the test
``tests/test_claims.py`` checks that the doc still says it, whitespace aside), ``bound`` what the test asserts.
docs/testing.md's table "Claims and their tests" is generated from the markers (``make docs``, or
``python tests/claims.py docs/testing.md``) and checked against them, so it cannot drift.
"""
from __future__ import annotations

import ast
import sys
from dataclasses import dataclass
from pathlib import Path

__all__ = ["BEGIN", "END", "Claim", "collect", "render", "normalised", "table_in", "write"]

TESTS = Path(__file__).resolve().parent
BEGIN, END = "<!-- claims: generated from the tests' claim markers (tests/claims.py) -->", "<!-- claims: end -->"


@dataclass(frozen=True)
class Claim:
    doc: str     # the doc that states it, from the repository's root
    quote: str   # what it states, as written there
    bound: str   # what the test asserts
    test: str    # tests/<file>::<test>


def _is_claim(node: ast.expr) -> bool:
    return (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "claim"
            and isinstance(node.func.value, ast.Attribute) and node.func.value.attr == "mark")


def _claims_of(path: Path) -> list[Claim]:
    """The claim markers decorating the test functions (and methods: ``Class::test``) of one file; ValueError for a
    claim marker anywhere else (``pytestmark``, ``pytest.param``), which the table would miss, or with arguments
    that are not three literal strings.
    """
    tree = ast.parse(path.read_text(), str(path))
    claims: list[Claim] = []

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.ClassDef):
                visit(child, f"{prefix}{child.name}::")
            elif isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                test = f"tests/{path.name}::{prefix}{child.name}"
                for decorator in child.decorator_list:
                    if _is_claim(decorator):
                        try:
                            args = [ast.literal_eval(a) for a in decorator.args]
                        except ValueError as err:
                            raise ValueError(f"{test}: claim(doc, quote, bound) takes literal strings "
                                             f"({err})") from None
                        if len(args) != 3 or decorator.keywords or not all(isinstance(a, str) and a for a in args):
                            raise ValueError(f"{test}: claim(doc, quote, bound) takes three non-empty strings")
                        claims.append(Claim(*args, test=test))

    visit(tree, "")
    used = sum(1 for node in ast.walk(tree) if _is_claim(node))
    if used != len(claims):
        raise ValueError(f"{path.name}: {used - len(claims)} claim marker(s) not on a test function's decorators "
                         f"(the table takes only those)")
    return claims


def collect(tests: Path = TESTS) -> list[Claim]:
    """Every claim marker on a test function of ``tests``/test_*.py, by doc, then test."""
    claims = [c for path in sorted(tests.glob("test_*.py")) for c in _claims_of(path)]
    return sorted(claims, key=lambda c: (c.doc, c.test, c.quote))


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def render(claims: list[Claim]) -> str:
    """The markdown table, between BEGIN and END."""
    rows = [f"| {c.doc} | {_cell(c.quote)} | `{c.test}` | {_cell(c.bound)} |" for c in claims]
    return "\n".join([BEGIN, "", "| doc | claim, as the doc states it | test | what the test asserts |",
                      "| --- | --- | --- | --- |", *rows, "", END])


def normalised(text: str) -> str:
    """Whitespace collapsed: a quote may wrap across lines in its doc."""
    return " ".join(text.split())


def table_in(doc: Path) -> str:
    """The generated block of ``doc`` (BEGIN to END); ValueError if it has none."""
    text = doc.read_text()
    if BEGIN not in text or END not in text:
        raise ValueError(f"{doc} has no generated claims table ({BEGIN} ... {END})")
    return text[text.index(BEGIN):text.index(END) + len(END)]


def write(doc: Path, tests: Path = TESTS) -> None:
    """Replace ``doc``'s generated block with the table of the markers."""
    text = doc.read_text()
    doc.write_text(text.replace(table_in(doc), render(collect(tests))))


if __name__ == "__main__":
    write(Path(sys.argv[1]))
