"""Carry Markdown edits from a notebook's ``.py`` into its ``.ipynb`` without running anything.

The ``.py`` (jupytext percent format) is the file people edit; the ``.ipynb`` holds the outputs
of the last real run. After a change to the prose only, this rebuilds the ``.ipynb``'s cells from
the ``.py``'s, keeping each code cell of the ``.ipynb`` (source, outputs, execution count) in
order. It refuses when the code cells differ: then the notebook must be run again
(``tools/execute_notebooks.py``).

    python tools/sync_markdown.py notebooks/05_training_pendulum.py [...]
"""

from __future__ import annotations

import sys
from pathlib import Path

import jupytext
import nbformat


def sync(script: Path) -> bool:
    """Rewrite ``script``'s paired ``.ipynb`` with the script's Markdown; True if anything changed."""
    paired = script.with_suffix(".ipynb")
    text = jupytext.read(script)
    stored = nbformat.read(paired, as_version=4)
    old_code = [cell for cell in stored.cells if cell.cell_type == "code"]
    new_code = [cell for cell in text.cells if cell.cell_type == "code"]
    if [cell.source for cell in old_code] != [cell.source for cell in new_code]:
        raise SystemExit(f"{script}: its code cells differ from {paired.name}'s: run it again instead")
    code = iter(old_code)
    old_prose = iter([cell for cell in stored.cells if cell.cell_type != "code"])
    cells = []
    for cell in text.cells:
        if cell.cell_type == "code":
            cells.append(next(code))
        else:
            kept = nbformat.v4.new_markdown_cell(cell.source) if cell.cell_type == "markdown" else cell
            kept.metadata = cell.metadata
            previous = next(old_prose, None)
            if previous is not None and "id" in previous:
                kept.id = previous.id  # the n-th prose cell keeps its id: the diff shows the edit only
            cells.append(kept)
    changed = [c.source for c in cells] != [c.source for c in stored.cells]
    if changed:
        stored.cells = cells
        nbformat.write(stored, paired)
    return changed


if __name__ == "__main__":
    for name in sys.argv[1:]:
        print(f"{name}: {'updated' if sync(Path(name)) else 'already in step'}")
