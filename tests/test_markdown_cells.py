"""No Markdown cell of the course is a ledger: at most about 350 words and 12 numbers each.

A results section reads best as a printed table beside a few sentences that say what it
shows; a cell that writes the table out as sentences fails here. Words are counted in the
prose (fenced code, tables and formulas left out, a code span one word); numbers are the
numerals of the prose outside code spans, formulas, tables and link targets ("2 000" is one
number; "Pendulum-v1", "04b" and "1e-2" in code are none; the "1." of a numbered list and the
"3." of a section's heading are labels, not numbers).

The course's notebooks and solutions are held to it as a ratchet:
``tests/markdown_cells_pending.txt`` lists the cells still over (notebook and the cell's
first line). The test fails on a cell over the limits that the list does not name, and on a
listed cell that is now within them or no longer exists (delete its line).
"""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
import pytest

from tools.markdown_text import fenced_lines

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted([*(ROOT / "notebooks").glob("*.ipynb"), *(ROOT / "solutions").glob("*.ipynb")])
PENDING = ROOT / "tests" / "markdown_cells_pending.txt"
MAX_WORDS, MAX_NUMBERS = 350, 12

TABLE_ROW = re.compile(r"^\s*\|")
MATH = re.compile(r"(?s)\$\$.+?\$\$|\\begin\{(\w+\*?)\}.+?\\end\{\1\}|(?<![\\$])\$[^$]+?(?<!\\)\$")
CODE_SPAN = re.compile(r"(?s)(`+).+?(?<!`)\1(?!`)")
LINK_TARGET = re.compile(r"\]\([^)]*\)|https?://\S+")
LABEL = re.compile(r"(?m)^(\s*(?:#+\s*)?)\d+[.)](?=\s)")  # "1. " of a numbered list, "## 3. " of a heading
NUMBER = re.compile(
    r"(?<![\w.\-/:])[-\u2212+±]?\d{1,3}(?:[ \u202f\u2009]\d{3})+(?![\w])"  # 2 000
    r"|(?<![\w.\-/:])[-\u2212+±]?\d+(?:[.,]\d+)*%?(?![\w])"
)
WORD = re.compile(r"\d+[^\W\d_]\w*|[-\u2212+±]?\d+(?:[.,]\d+)*%?|[^\W\d_][\w'’\-]*")  # a number is one word


def prose(markdown: str) -> str:
    """The cell without fenced code, table rows, formulas and link targets; code spans as one word."""
    lines = [line for line, fenced in fenced_lines(markdown) if not fenced and not TABLE_ROW.match(line)]
    text = LABEL.sub(r"\1", "\n".join(lines))  # a list item's or a section's number labels, it states nothing
    text = CODE_SPAN.sub(" code ", text)
    text = MATH.sub(" ", text)
    return LINK_TARGET.sub("]", text)


def counts(markdown: str) -> tuple[int, int]:
    """(words, numbers) of a Markdown cell's prose."""
    text = prose(markdown)
    return len(WORD.findall(text)), len(NUMBER.findall(text))


def first_line(markdown: str) -> str:
    return next((line.strip() for line in markdown.splitlines() if line.strip()), "")[:70].rstrip()


def over_limits(path: Path) -> list[str]:
    """``notebook | first line`` of each Markdown cell over the limits, as the pending list writes it."""
    found = []
    for cell in nbformat.read(path, as_version=4).cells:
        if cell.cell_type == "markdown":
            words, numbers = counts(cell.source)
            if words > MAX_WORDS or numbers > MAX_NUMBERS:
                found.append(f"{path.parent.name}/{path.name} | {first_line(cell.source)}")
    return found


def pending() -> list[str]:
    return [line.rstrip() for line in PENDING.read_text(encoding="utf-8").splitlines()
            if line.strip() and not line.startswith("#")]  # fmt: skip


def test_no_cell_over_the_limits_beyond_the_pending_list():
    found = {entry for path in NOTEBOOKS for entry in over_limits(path)}
    listed = set(pending())
    new, fixed = sorted(found - listed), sorted(listed - found)
    assert not new, (f"Markdown cells over {MAX_WORDS} words or {MAX_NUMBERS} numbers: move the numbers into a "
                     f"printed table, or split the cell under headings: {new}")  # fmt: skip
    assert not fixed, (
        f"these cells are within the limits now (or gone): delete their lines from {PENDING.name}: {fixed}"
    )


def test_the_pending_list_names_each_cell_once():
    assert len(pending()) == len(set(pending()))


def test_words_and_numbers_are_counted_in_the_prose_only():
    cell = (
        "## Results\n\nThe critic ends +11.5 above (seeds +5.9, +10.4 and 18.1) after 2 000 steps, 81% of them.\n\n"
        "| agent | bias |\n|---|---|\n| DDPG | +11.5 |\n\n"
        "```python\nx = 1.5\n```\n"
        "With `tau = 0.005` on Pendulum-v1, notebook 04b, $\\gamma = 0.99$, see [2015](https://x.org/1509.02971).\n"
    )
    words, numbers = counts(cell)
    assert numbers == 7  # +11.5, +5.9, +10.4, 18.1, 2 000, 81%, the link's text 2015
    assert words == 26  # 18 words ("Pendulum-v1", "04b" and a code span one each), 8 numerals ("2 000" two)
    assert counts("$$\nJ = 1 + 2 + 3\n$$\n") == (0, 0)
    # labels state nothing: a numbered list's markers and a heading's section number
    assert counts("## 3. Runs\n\n1. train it\n2. test it 10 times\n   1) nested\n")[1] == 1  # only the 10


def test_a_long_cell_and_a_ledger_are_over_the_limits(tmp_path):
    long_cell = " ".join(["word"] * 351)
    ledger = "Seeds " + ", ".join(f"-1{i}.5" for i in range(13)) + "."
    fine = "A short cell with 12 numbers: " + ", ".join(str(i) for i in range(11)) + "."
    notebook = nbformat.v4.new_notebook(
        cells=[nbformat.v4.new_markdown_cell(text) for text in (long_cell, ledger, fine)]
    )
    path = tmp_path / "notebooks" / "a.ipynb"
    path.parent.mkdir()
    nbformat.write(notebook, path)
    assert over_limits(path) == [
        f"notebooks/a.ipynb | {long_cell[:70].rstrip()}",
        f"notebooks/a.ipynb | {ledger[:70].rstrip()}",
    ]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_notebook_is_read(path):
    over_limits(path)
