"""Small helpers of tools/: what they write into the committed notebooks."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
from execute_notebooks import settle_carriage_returns  # noqa: E402


def test_a_progress_bars_redraws_are_saved_as_its_last_state():
    redraws = "Episode 0, Avg Reward: -1200.00\n\r  0%|  | 0/3\r 33%|# | 1/3\r100%|##| 3/3, avg10=-900\nTest\n"
    assert settle_carriage_returns(redraws) == "Episode 0, Avg Reward: -1200.00\n100%|##| 3/3, avg10=-900\nTest\n"
    assert settle_carriage_returns("no bar\n") == "no bar\n"


def test_only_the_last_redraw_of_a_progress_bar_is_kept_in_a_cell():
    import nbformat
    from execute_notebooks import tidy_progress_bars

    def stream(name, text):
        return nbformat.v4.new_output("stream", name=name, text=text)

    cell = nbformat.v4.new_code_cell("train(...)")
    cell.outputs = [stream("stderr", "  0%|  | 0/20"), stream("stdout", "Episode 0, Avg Reward: -1.00\n"),
                    stream("stderr", " 50%|# | 10/20"), stream("stdout", "Episode 10, Avg Reward: -0.50\n"),
                    stream("stderr", "100%|##| 20/20"), stream("stderr", "a warning\n")]  # fmt: skip
    notebook = nbformat.v4.new_notebook(cells=[cell])
    tidy_progress_bars(notebook)
    assert [(o.name, o.text) for o in notebook.cells[0].outputs] == [
        ("stdout", "Episode 0, Avg Reward: -1.00\n"), ("stdout", "Episode 10, Avg Reward: -0.50\n"),
        ("stderr", "100%|##| 20/20"), ("stderr", "a warning\n"),
    ]  # fmt: skip


def test_blank_stream_outputs_are_dropped_but_a_printed_blank_line_stays():
    import nbformat
    from execute_notebooks import drop_blank_streams

    def stream(name, text):
        return nbformat.v4.new_output("stream", name=name, text=text)

    # What notebook 05 saved: the bar, the next print, then the bar's closing newline on its own.
    cell = nbformat.v4.new_code_cell("train(...)")
    cell.outputs = [stream("stderr", "100%|##| 200/200"), stream("stdout", "\n200 episodes\n"), stream("stderr", "\n"),
                    stream("stderr", " \t\n"), stream("stdout", ""), stream("stdout", "\n"),
                    nbformat.v4.new_output("execute_result", data={"text/plain": "''"}, execution_count=1)]  # fmt: skip
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# t"), cell])
    drop_blank_streams(notebook)
    assert [(o.output_type, o.get("name"), o.get("text")) for o in notebook.cells[1].outputs] == [
        ("stream", "stderr", "100%|##| 200/200"), ("stream", "stdout", "\n200 episodes\n"),
        ("stream", "stdout", "\n"), ("execute_result", None, None),
    ]  # fmt: skip


def test_a_closed_progress_bar_sends_its_last_newline_before_the_next_print(monkeypatch):
    """tqdm leaves its closing newline unflushed; in a kernel it then arrives after the next print."""
    import io

    from ddpg_tf.progress import ProgressBar

    class Recorder(io.StringIO):
        """A stream that remembers what had been flushed when."""

        def __init__(self):
            super().__init__()
            self.flushed = []

        def flush(self):
            self.flushed.append(self.getvalue())

    recorder = Recorder()
    monkeypatch.setattr(sys, "stderr", recorder)
    bar = ProgressBar(2)
    bar.update([-1.0], 10)
    bar.update([-1.0, -2.0], 20)
    bar.close()
    assert "2/2" in recorder.getvalue() and recorder.getvalue().endswith("\n")
    assert recorder.flushed[-1] == recorder.getvalue()  # everything, the newline included, was flushed


def test_make_lab_opens_python_files_as_notebooks_and_passes_options_on():
    """The JupyterLab default kept in the repository, and the Makefile pointing JupyterLab at it."""
    import json
    import re

    root = Path(__file__).resolve().parent.parent
    overrides = json.loads((root / ".jupyterlab" / "settings" / "overrides.json").read_text())
    assert overrides["@jupyterlab/docmanager-extension:plugin"]["defaultViewers"]["python"] == "Jupytext Notebook"
    recipe = re.search(r"^lab:.*?(?=^\S|\Z)", (root / "Makefile").read_text(), re.MULTILINE | re.DOTALL).group()
    assert '--LabApp.app_settings_dir="$(CURDIR)/.jupyterlab/settings"' in recipe and "$(ARGS)" in recipe
