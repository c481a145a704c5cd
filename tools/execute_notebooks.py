"""Execute course notebooks from their ``.py`` scripts and write the outputs into the ``.ipynb``.

The ``.py`` (jupytext percent format) is the file people edit; this runs it in a
fresh kernel, in the notebook's own folder, and saves the executed notebook beside
it, so both files of the pair hold the same cells.

    python tools/execute_notebooks.py notebooks/*.py          # full runs (make notebooks)
    DDPG_QUICK=1 python tools/execute_notebooks.py notebooks/01_*.py   # a quick look
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from pathlib import Path

import jupytext
import nbclient
import nbformat

KERNELSPEC = {"name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python"}


def settle_carriage_returns(text: str) -> str:
    """What a terminal would show: each line keeps only what follows its last carriage return.

    A progress bar redraws itself with ``\\r``; saved raw, every redraw would stay in the file.
    """
    return "\n".join(line.rstrip("\r").rsplit("\r", 1)[-1] for line in text.split("\n"))


PROGRESS_BAR = re.compile(r"\d+%\|")


def tidy_progress_bars(notebook: nbformat.NotebookNode) -> None:
    """Keep a progress bar's last state only: the kernel sends every redraw as an output of its own."""
    for cell in notebook.cells:
        outputs = cell.get("outputs", [])
        for output in outputs:
            if output.get("output_type") == "stream":
                output["text"] = settle_carriage_returns(output["text"])
        bars = [i for i, o in enumerate(outputs) if o.get("output_type") == "stream" and o.get("name") == "stderr"
                and PROGRESS_BAR.search(o["text"])]  # fmt: skip
        superseded = set(bars[:-1])
        if superseded:
            cell["outputs"] = [o for i, o in enumerate(outputs) if i not in superseded]


def drop_blank_streams(notebook: nbformat.NotebookNode) -> None:
    """Remove stream outputs that show nothing but would still draw a band.

    An empty stream, or stderr holding only whitespace (a progress bar's closing
    newline), is an empty pink block in JupyterLab. Whitespace on stdout stays: a
    ``print()`` of a blank line is meant.
    """
    for cell in notebook.cells:
        if "outputs" in cell:
            cell["outputs"] = [o for o in cell["outputs"] if not (o.get("output_type") == "stream" and (
                o["text"] == "" or (o.get("name") == "stderr" and not o["text"].strip())))]  # fmt: skip


def execute(script: Path, timeout: int) -> float:
    notebook = jupytext.read(script)
    notebook.metadata["kernelspec"] = KERNELSPEC
    start = time.perf_counter()
    client = nbclient.NotebookClient(
        notebook, timeout=timeout, kernel_name="python3", resources={"metadata": {"path": str(script.parent)}}
    )
    client.execute()
    tidy_progress_bars(notebook)
    drop_blank_streams(notebook)
    jupytext.write(notebook, script.with_suffix(".ipynb"))
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scripts", type=Path, nargs="+")
    parser.add_argument("--timeout", type=int, default=3600, help="seconds per cell")
    args = parser.parse_args()
    for script in args.scripts:
        print(f"executing {script} ...", flush=True)
        seconds = execute(script, args.timeout)
        print(f"  wrote {script.with_suffix('.ipynb')} in {seconds:.0f} s", flush=True)


if __name__ == "__main__":
    sys.exit(main())
