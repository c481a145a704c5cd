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
