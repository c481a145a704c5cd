"""Generate the exercise notebooks from the worked solutions, so the two cannot drift apart.

A solution (``solutions/NN_name.py``, jupytext percent format) marks what the
learner writes:

* lines between ``### BEGIN SOLUTION`` and ``### END SOLUTION`` (nbgrader's markers)
  become ``# YOUR CODE HERE`` and ``raise NotImplementedError()``, at the markers'
  indentation; put them inside function bodies, so that the exercise still runs
  from top to bottom and its ``check`` cells report the unfinished task;
* a cell tagged ``solution`` (``# %% tags=["solution"]``) is left out of the exercise,
  e.g. the discussion of the measured results.

    python tools/make_exercises.py           # writes exercises/NN_name.py and .ipynb
    python tools/make_exercises.py --check   # exit 1 if a committed exercise is stale
"""

from __future__ import annotations

import argparse
import copy
import re
import sys
from pathlib import Path

import jupytext
import nbformat

ROOT = Path(__file__).resolve().parent.parent
BEGIN = re.compile(r"^(\s*)### BEGIN SOLUTION\s*$")
END = re.compile(r"^\s*### END SOLUTION\s*$")


def strip_solutions(source: str) -> str:
    """Replace every BEGIN/END SOLUTION block with a placeholder at the same indentation."""
    lines, out, indent = source.splitlines(), [], None
    for number, line in enumerate(lines, 1):
        begin = BEGIN.match(line)
        if begin:
            if indent is not None:
                raise ValueError(f"line {number}: BEGIN SOLUTION inside another solution block")
            indent = begin.group(1)
            out += [f"{indent}# YOUR CODE HERE", f"{indent}raise NotImplementedError()"]
        elif END.match(line):
            if indent is None:
                raise ValueError(f"line {number}: END SOLUTION without BEGIN SOLUTION")
            indent = None
        elif indent is None:
            out.append(line)
    if indent is not None:
        raise ValueError("a BEGIN SOLUTION block is never closed")
    return "\n".join(out)


def exercise_from_solution(solution: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """The learner's notebook: solution blocks replaced, solution-only cells dropped, no outputs."""
    exercise = copy.deepcopy(solution)
    exercise.cells = [c for c in exercise.cells if "solution" not in c.metadata.get("tags", [])]
    for cell in exercise.cells:
        if cell.cell_type == "code":
            cell.source = strip_solutions(cell.source)
            cell.outputs, cell.execution_count = [], None
    return exercise


def generated(solution_path: Path) -> str:
    exercise = exercise_from_solution(jupytext.read(solution_path))
    return jupytext.writes(exercise, fmt="py:percent")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="only report stale exercises")
    args = parser.parse_args()
    stale = []
    for solution_path in sorted((ROOT / "solutions").glob("[0-9]*.py")):
        target = ROOT / "exercises" / solution_path.name
        text = generated(solution_path)
        current = target.read_text() if target.is_file() else None
        if args.check:
            if current != text:
                stale.append(target)
            continue
        if current == text and target.with_suffix(".ipynb").is_file():
            continue  # unchanged: rewriting would only give the cells new random ids
        target.write_text(text)
        jupytext.write(jupytext.reads(text, fmt="py:percent"), target.with_suffix(".ipynb"))
        print(f"wrote {target.relative_to(ROOT)} and its .ipynb")
    for path in stale:
        print(f"stale: {path.relative_to(ROOT)} (run python tools/make_exercises.py)")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
