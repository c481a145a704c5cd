"""Which numbers in a notebook's prose the notebook itself shows, and which it does not.

A number with a decimal point in a Markdown cell is *backed* when the same number, to
the prose's precision, appears in one of the notebook's outputs or code cells: then the
learner sees where it comes from, and a re-run that changes it shows the change beside
the sentence. A number quoted from elsewhere is *cited* when it is the text of a
Markdown link, which names its source as a reader would expect:

    rl-baselines3-zoo reports [-151.855](https://github.com/DLR-RM/rl-baselines3-zoo/blob/master/benchmark.md)
    as notebook 07c's seed 4 scored [-717.3](07c_paper_details.ipynb)

A link to another notebook of the course is checked too: the number must appear in that
notebook's outputs or code. Everything else is *unbacked*.

    python tools/prose_numbers.py notebooks/*.ipynb solutions/*.ipynb   # lists the unbacked ones
    python tools/prose_numbers.py --shrink-pending tests/prose_numbers_pending.txt notebooks/*.ipynb solutions/*.ipynb
"""

from __future__ import annotations

import json
import re
import sys
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

MINUS = "\u2212"
PROSE_NUMBER = re.compile(r"(?<![\w.\-\u2212/:])[-\u2212]?\d+\.\d+(?![\d.]*\d)(?!\w)")  # arXiv:1509.02971 aside
ANY_NUMBER = re.compile(r"[-\u2212]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
LINK = re.compile(r"\[([^\]]*)\]\(([^)\s]+)[^)]*\)")


@dataclass(frozen=True)
class Claim:
    """A number in a notebook's prose that nothing beside it shows."""

    notebook: str
    cell: int
    number: str
    context: str

    def key(self) -> str:
        return f"{self.notebook} cell {self.cell}: {self.number}"


def _cells(notebook: Path) -> list[dict]:
    return json.loads(notebook.read_text())["cells"]


def _text(value: str | list[str]) -> str:
    return value if isinstance(value, str) else "".join(value)


def shown_numbers(notebook: Path) -> list[float]:
    """Every number in the notebook's code and text outputs (images and HTML tables' markup aside)."""
    texts = []
    for cell in _cells(notebook):
        if cell["cell_type"] != "code":
            continue
        texts.append(_text(cell["source"]))
        for output in cell.get("outputs", []):
            if output.get("output_type") == "stream":
                texts.append(_text(output.get("text", "")))
            for mime, value in output.get("data", {}).items():
                if mime.startswith("text/"):
                    texts.append(_text(value))
    values = []
    for text in texts:
        for match in ANY_NUMBER.finditer(text):
            try:
                values.append(float(match.group().replace(MINUS, "-")))
            except ValueError:
                continue
    return values


def is_shown(number: str, shown: Iterable[float]) -> bool:
    """``number`` (as the prose writes it) is one of ``shown`` rounded to the prose's decimals (sign aside)."""
    decimals = len(number.split(".")[1])
    value = abs(float(number.replace(MINUS, "-")))
    tolerance = 0.5 * 10**-decimals + 1e-9
    return any(abs(abs(x) - value) <= tolerance for x in shown)


def _prose_numbers(markdown: str) -> Iterator[tuple[str, str, str | None]]:
    """(number, context, link target or None) for each decimal number in a Markdown cell."""
    cited: list[tuple[int, int, str]] = [(m.start(1), m.end(1), m.group(2)) for m in LINK.finditer(markdown)]
    targets = [(m.start(2), m.end(2)) for m in LINK.finditer(markdown)]
    for match in PROSE_NUMBER.finditer(markdown):
        start = match.start()
        if any(a <= start < b for a, b in targets) or _in_url(markdown, start):
            continue  # a number inside a link's address is part of the address
        target = next((t for a, b, t in cited if a <= start < b), None)
        context = markdown[max(0, start - 50) : match.end() + 30].replace("\n", " ")
        yield match.group(), context, target


def _in_url(text: str, position: int) -> bool:
    word_start = max(text.rfind(" ", 0, position), text.rfind("\n", 0, position), text.rfind("(", 0, position))
    return "://" in text[word_start + 1 : position]


def unbacked(notebook: Path) -> list[Claim]:
    """The prose's decimal numbers that are neither shown by ``notebook`` nor cited by a link."""
    shown = shown_numbers(notebook)
    claims = []
    for index, cell in enumerate(_cells(notebook)):
        if cell["cell_type"] != "markdown":
            continue
        for number, context, target in _prose_numbers(_text(cell["source"])):
            if target is None:
                if not is_shown(number, shown):
                    claims.append(Claim(notebook.name, index, number, context))
                continue
            linked = (notebook.parent / target.split("#")[0]).resolve() if "://" not in target else None
            if linked is not None and linked.suffix == ".ipynb":
                if not linked.exists() or not is_shown(number, shown_numbers(linked)):
                    claims.append(Claim(notebook.name, index, number, f"{context} (not in {target})"))
            # a link to anything else (a paper, the zoo's results) names the number's source
    return claims


def pending_entry(claim: Claim) -> str:
    """How a claim is listed in ``tests/prose_numbers_pending.txt``: notebook and number (cells move)."""
    return f"{claim.notebook} {claim.number}"


def shrink_pending(pending: Path, paths: list[str]) -> int:
    """Drop the lines of ``pending`` whose numbers are now backed; refuse if a new one appeared."""
    import collections

    lines = pending.read_text().splitlines()
    header = [line for line in lines if line.startswith("#") or not line.strip()]
    listed = collections.Counter(line.strip() for line in lines if line.strip() and not line.startswith("#"))
    found = collections.Counter(pending_entry(claim) for path in paths for claim in unbacked(Path(path)))
    new = found - listed
    if new:
        print(f"new unbacked numbers (show or cite them; the list only shrinks): {sorted(new.elements())}")
        return 1
    pending.write_text("\n".join([*header, *sorted(found.elements())]) + "\n")
    print(f"{sum(listed.values()) - sum(found.values())} lines dropped, {sum(found.values())} left")
    return 0


def main(paths: list[str]) -> int:
    if paths and paths[0] == "--shrink-pending":
        return shrink_pending(Path(paths[1]), paths[2:])
    total = 0
    for path in paths:
        found = unbacked(Path(path))
        total += len(found)
        for claim in found:
            print(f"{claim.key():45s} ...{claim.context}...")
    print(f"{total} unbacked numbers in {len(paths)} notebooks")
    return 1 if total else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
