"""tools/sync_markdown.py carries prose edits into the .ipynb and keeps every output; code edits it refuses."""

import sys
from pathlib import Path

import jupytext
import nbformat
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
from sync_markdown import sync  # noqa: E402


def pair(tmp_path, prose, code="print(1)"):
    script = tmp_path / "a.py"
    script.write_text(f"# %% [markdown]\n# {prose}\n\n# %%\n{code}\n")
    return script


def test_prose_edits_reach_the_ipynb_and_the_outputs_stay(tmp_path):
    script = pair(tmp_path, "Old words.")
    notebook = jupytext.read(script)
    notebook.cells[1].outputs = [nbformat.v4.new_output("stream", name="stdout", text="1\n")]
    notebook.cells[1].execution_count = 7
    notebook.cells[0].id = "prose-0"
    nbformat.write(notebook, tmp_path / "a.ipynb")
    pair(tmp_path, "New words.")
    assert sync(script) is True
    stored = nbformat.read(tmp_path / "a.ipynb", as_version=4)
    assert stored.cells[0].source == "New words."
    assert stored.cells[0].id == "prose-0"  # kept: the .ipynb's diff shows the edit and nothing else
    assert stored.cells[1].outputs[0].text == "1\n" and stored.cells[1].execution_count == 7
    assert sync(script) is False  # in step now


def test_a_code_edit_is_refused(tmp_path):
    script = pair(tmp_path, "Words.")
    nbformat.write(jupytext.read(script), tmp_path / "a.ipynb")
    pair(tmp_path, "Words.", code="print(2)")
    with pytest.raises(SystemExit, match="run it again"):
        sync(script)
