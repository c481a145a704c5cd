"""Every number the prose states is shown beside it, or cited by a link (``tools/prose_numbers.py``).

The rule is proven on synthetic notebooks first. On the course's notebooks it is a ratchet:
``tests/prose_numbers_pending.txt`` lists the numbers still unbacked (notebook and number),
and the test fails on any number not in that list (a new claim without its output, or a
re-run that changed an output the prose quotes) and on a listed number that is now backed
(so the list only shrinks: delete its line).
"""

from __future__ import annotations

import collections
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))

from prose_numbers import pending_entry, unbacked  # noqa: E402

NOTEBOOKS = sorted([*(ROOT / "notebooks").glob("*.ipynb"), *(ROOT / "solutions").glob("*.ipynb")])
PENDING = ROOT / "tests" / "prose_numbers_pending.txt"


def notebook(tmp_path: Path, name: str, markdown: str, code: str = "", output: str = "") -> Path:
    cell = nbformat.v4.new_code_cell(code)
    if output:
        cell.outputs = [nbformat.v4.new_output("stream", name="stdout", text=output)]
    path = tmp_path / name
    nbformat.write(nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell(markdown), cell]), path)
    return path


def numbers(claims) -> list[str]:
    return [claim.number for claim in claims]


def test_a_stale_number_is_caught(tmp_path):
    path = notebook(tmp_path, "a.ipynb", "The test mean was -99.75 and the loss 0.031.", output="test mean -101.32\n")
    assert numbers(unbacked(path)) == ["-99.75", "0.031"]


def test_a_number_shown_in_an_output_or_code_is_backed_to_the_prose_precision(tmp_path):
    path = notebook(tmp_path, "a.ipynb", "It scored \u2212101.3 with tau 0.005, about 12.0 times better.",
                    code="agent = make(tau=0.005)", output="test mean -101.32\nratio 11.96\n")  # fmt: skip
    assert unbacked(path) == []
    wrong_precision = notebook(tmp_path, "b.ipynb", "It scored -101.4.", output="test mean -101.32\n")
    assert numbers(unbacked(wrong_precision)) == ["-101.4"]


def test_a_number_in_a_link_is_cited_and_a_linked_notebook_is_checked(tmp_path):
    notebook(tmp_path, "source.ipynb", "Text.", output="seed 4: -717.3\n")
    path = notebook(tmp_path, "a.ipynb", "The zoo reports [-151.855](https://github.com/DLR-RM/rl-baselines3-zoo) "
                    "and notebook 07c's seed 4 [-717.3](source.ipynb), but not [-1462.32](source.ipynb).")  # fmt: skip
    claims = unbacked(path)
    assert numbers(claims) == ["-1462.32"] and "not in source.ipynb" in claims[0].context


def test_versions_addresses_and_identifiers_are_not_claims(tmp_path):
    path = notebook(tmp_path, "a.ipynb", "TensorFlow 2.21.0, arXiv:1509.02971, see https://x.org/v1.5/page.")
    assert unbacked(path) == []


def test_the_course_states_no_unbacked_number_beyond_the_pending_list():
    found = collections.Counter(pending_entry(claim) for path in NOTEBOOKS for claim in unbacked(path))
    listed = collections.Counter(line.strip() for line in PENDING.read_text().splitlines()
                                 if line.strip() and not line.startswith("#"))  # fmt: skip
    new = sorted((found - listed).elements())
    fixed = sorted((listed - found).elements())
    assert not new, f"numbers in the prose that no output, code or link shows (print them, or cite them): {new}"
    assert not fixed, f"these are backed now: delete their lines from {PENDING.name}: {fixed}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda path: path.name)
def test_the_checker_reads_every_notebook(path):
    unbacked(path)  # no notebook trips the reader
