"""The committed outputs are what a learner sees first: nothing in them may look like an error.

Every committed ``.ipynb`` (notebooks, exercises, solutions) is read as it is, without
running it, and each rule below names the notebook, the cell (0-based index in the
``.ipynb``) and the text it objects to. Each rule is checked on a tiny synthetic
notebook first, so a rule that stopped catching its fault would fail here too.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from pathlib import Path

import jupytext
import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
FOLDERS = ("notebooks", "exercises", "solutions")
NOTEBOOKS = sorted(p for folder in FOLDERS for p in (ROOT / folder).glob("*.ipynb"))

# What a rule reports: (cell index, what is wrong, the offending text).
Problem = tuple[int, str, str]
OutputRule = Callable[[dict], "tuple[str, str] | None"]


def output_texts(output: dict) -> Iterator[str]:
    """Every piece of text an output shows (stream, text/* data, an error's parts); images are skipped."""
    if output.get("output_type") == "stream":
        yield output.get("text", "")
    for mime, value in output.get("data", {}).items():
        if mime.startswith("text/") or mime == "application/json":
            yield value if isinstance(value, str) else str(value)
    if output.get("output_type") == "error":
        yield output.get("ename", "")
        yield output.get("evalue", "")
        yield from output.get("traceback", [])


def error_output(output: dict) -> tuple[str, str] | None:
    """A cell that raised: the course promises that every notebook runs to its end."""
    if output.get("output_type") == "error":
        return "error output", f"{output.get('ename')}: {output.get('evalue')}"
    return None


TRACEBACK = re.compile(r"Traceback \(most recent call last\)|^\s*File \"[^\"]+\", line \d+", re.MULTILINE)


def traceback_text(output: dict) -> tuple[str, str] | None:
    """A traceback printed as text (a caught exception, a warning with its stack) rather than raised."""
    for text in output_texts(output):
        if match := TRACEBACK.search(text):
            return "traceback", text[match.start() :]
    return None


# tqdm's line: an optional description, NN%, the bar between pipes, then n/total and the rest.
PROGRESS_BAR_LINE = re.compile(r"[^\n\r]*\b\d{1,3}%\|[^\n\r]*\|[^\n\r]*\d+/\d+[^\n\r]*")


def stray_stderr(output: dict) -> tuple[str, str] | None:
    """stderr is shown as a pink error block: only a progress bar's final state may stand there."""
    if output.get("output_type") != "stream" or output.get("name") != "stderr":
        return None
    text = output.get("text", "")
    if PROGRESS_BAR_LINE.fullmatch(text.removesuffix("\n")):
        return None
    return "stderr that is not a progress bar's final line", text


ANSI_ESCAPE = re.compile(r"\x1b\[?[0-9;]*[A-Za-z]?")


def ansi_escape(output: dict) -> tuple[str, str] | None:
    """Terminal colour codes: a notebook shows them as raw ``[31m`` noise (or hides what they colour)."""
    for text in output_texts(output):
        if match := ANSI_ESCAPE.search(text):
            return "terminal escape code", text[max(0, match.start() - 40) : match.end() + 40]
    return None


# An absolute path of the machine that ran the notebook; relative paths such as runs/full/ are fine.
MACHINE_PATH = re.compile(
    r"(?<![\w.~-])/(?:work|root|tmp|home|usr|opt|mnt|var|srv|Users)/|site-packages|dist-packages|\.venv\b"
)


def machine_path(output: dict) -> tuple[str, str] | None:
    """A path that says where the author's files were: meaningless (and private) on anyone else's machine."""
    for text in output_texts(output):
        if match := MACHINE_PATH.search(text):
            return "absolute path of this machine", text[max(0, match.start() - 40) : match.end() + 60]
    return None


BARE_BOOLEANS = {"True", "False", "np.True_", "np.False_"}


def bare_boolean(output: dict) -> tuple[str, str] | None:
    """A lone ``True`` under a verdict: a check's return value shown because it was the cell's last line."""
    if output.get("output_type") == "execute_result":
        value = output.get("data", {}).get("text/plain", "")
        value = value if isinstance(value, str) else "".join(value)
        if value.strip() in BARE_BOOLEANS:
            return "bare boolean result", value
    return None


OUTPUT_RULES: tuple[OutputRule, ...] = (error_output, traceback_text, stray_stderr, ansi_escape, machine_path,
                                        bare_boolean)  # fmt: skip


def output_problems(notebook: nbformat.NotebookNode, rules: tuple[OutputRule, ...] = OUTPUT_RULES) -> list[Problem]:
    problems = []
    for index, cell in enumerate(notebook.cells):
        for output in cell.get("outputs", []):
            for rule in rules:
                if found := rule(output):
                    problems.append((index, *found))
    return problems


def kernelspec_problems(notebook: nbformat.NotebookNode, script: nbformat.NotebookNode | None) -> list[str]:
    """Without a kernelspec JupyterLab asks for a kernel and marks the file modified as soon as it opens."""
    problems = []
    specs = {".ipynb metadata": notebook.metadata.get("kernelspec")}
    if script is not None:
        specs[".py jupytext header"] = script.metadata.get("kernelspec")
    for where, spec in specs.items():
        if not spec or not spec.get("name") or not spec.get("display_name"):
            problems.append(f"no kernelspec (name and display_name) in the {where}: {spec!r}")
    if len(specs) == 2 and all(specs.values()) and specs[".ipynb metadata"] != specs[".py jupytext header"]:
        problems.append(f"the kernelspecs differ: {specs}")
    return problems


def report(path: Path, problems: list[Problem]) -> str:
    lines = [f"{path.relative_to(ROOT)}: {len(problems)} problem(s)"]
    for index, what, text in problems:
        shown = text if len(text) <= 200 else text[:200] + "..."
        lines.append(f"  cell {index}: {what}: {shown!r}")
    return "\n".join(lines)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: str(p.relative_to(ROOT)))
def test_committed_outputs_are_clean(path):
    problems = output_problems(nbformat.read(path, as_version=4))
    assert not problems, report(path, problems)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: str(p.relative_to(ROOT)))
def test_both_files_of_the_pair_name_a_kernel(path):
    script = path.with_suffix(".py")
    problems = kernelspec_problems(
        nbformat.read(path, as_version=4), jupytext.read(script) if script.is_file() else None
    )
    assert not problems, f"{path.relative_to(ROOT)}: " + "; ".join(problems)


def test_there_are_notebooks_to_check():
    assert {p.parent.name for p in NOTEBOOKS} == set(FOLDERS) and len(NOTEBOOKS) >= 17


# ---- each rule on a tiny synthetic notebook: it must catch its fault and leave clean outputs alone ----


def stream(name: str, text: str) -> nbformat.NotebookNode:
    return nbformat.v4.new_output("stream", name=name, text=text)


def result(text: str) -> nbformat.NotebookNode:
    return nbformat.v4.new_output("execute_result", data={"text/plain": text}, execution_count=1)


def notebook_with(*outputs: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """A clean cell, then a cell holding ``outputs`` (so the fault must be reported at cell 2)."""
    clean = nbformat.v4.new_code_cell("train(agent, env)", outputs=CLEAN_OUTPUTS)
    faulty = nbformat.v4.new_code_cell("x", outputs=list(outputs))
    return nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# t"), clean, faulty])


# What a good notebook shows: the tutorial's lines, a finished progress bar, values, a figure.
CLEAN_OUTPUTS = [
    stream("stdout", "Episode 0, Avg Reward: -1353.77\nagent saved to runs/full/pendulum_agent\n"),
    stream("stderr", "100%|██████████| 200/200 [02:33<00:00,  1.30episode/s, avg10=-161.5, steps=40000]"),
    stream("stderr", " 45%|████▌     | 90/200 [00:40<00:49,  2.2episode/s, avg10=-300.0, steps=18000]\n"),
    stream("stdout", "reloaded agent acts identically: True\n"),
    result("(-161.5, True)"),
    result("'True'"),
    nbformat.v4.new_output(
        "display_data",
        data={"image/png": "iVBORw0KGgo/tmp/site-packages", "text/plain": "<Figure size 640x480 with 1 Axes>"},
    ),  # fmt: skip
]


def test_clean_outputs_pass_every_rule():
    assert output_problems(notebook_with(*CLEAN_OUTPUTS)) == []


def test_an_error_output_is_caught():
    error = nbformat.v4.new_output("error", ename="ValueError", evalue="bad shape", traceback=["ValueError: bad"])
    assert output_problems(notebook_with(error), (error_output,)) == [(2, "error output", "ValueError: bad shape")]


def test_a_printed_traceback_is_caught():
    text = 'oops\nTraceback (most recent call last):\n  File "x.py", line 3, in <module>\nKeyError: 1\n'
    [(cell, what, shown)] = output_problems(notebook_with(stream("stdout", text)), (traceback_text,))
    assert (cell, what) == (2, "traceback") and shown.startswith("Traceback") and "KeyError" in shown


@pytest.mark.parametrize("text", [
    "\n",  # the empty band a progress bar's close left behind
    "   ",
    "WARNING: All log messages before absl::InitializeLog() is called are written to STDERR\n",
    "I0000 00:00:1797293602.111760    7056 port.cc:153] oneDNN custom operations are on.\n",
    "100%|##| 20/20 [00:01<00:00]\nUserWarning: something\n",  # a warning after the bar in one output
    " 50%|# | 10/20\r100%|##| 20/20",  # redraws left in the file
])  # fmt: skip
def test_stderr_other_than_a_progress_bars_last_line_is_caught(text):
    problems = output_problems(notebook_with(stream("stderr", text)), (stray_stderr,))
    assert problems == [(2, "stderr that is not a progress bar's final line", text)]


def test_terminal_colour_codes_are_caught():
    text = "\x1b[33mUserWarning: Box low's precision lowered\x1b[0m\n"
    [(cell, what, shown)] = output_problems(notebook_with(stream("stdout", text)), (ansi_escape,))
    assert (cell, what) == (2, "terminal escape code") and "\x1b[33m" in shown
    error = nbformat.v4.new_output("error", ename="E", evalue="e", traceback=["\x1b[0;31mE\x1b[0m"])
    assert output_problems(notebook_with(error), (ansi_escape,))[0][:2] == (2, "terminal escape code")


@pytest.mark.parametrize("text", [
    "/work/main/.venv/lib/python3.11/site-packages/gymnasium/spaces/box.py:235: UserWarning",
    "saved to /tmp/tmpab12/agent\n",
    "data in /home/alice/ddpg-tf/runs\n",
    "/root/.cache/x\n",
    "C:\\Users\\x\\.venv\\Lib\n",
    "<pre>/usr/lib/python3/dist-packages/foo.py</pre>",
])  # fmt: skip
def test_absolute_machine_paths_are_caught(text):
    outputs = [
        stream("stdout", text),
        result(repr(text)),
        nbformat.v4.new_output("display_data", data={"text/html": text}),
    ]
    problems = output_problems(notebook_with(*outputs), (machine_path,))
    assert [(cell, what) for cell, what, _ in problems] == [(2, "absolute path of this machine")] * 3


@pytest.mark.parametrize("value", ["True", "False", "np.True_", "np.False_\n"])
def test_a_bare_boolean_result_is_caught(value):
    assert output_problems(notebook_with(result(value)), (bare_boolean,)) == [(2, "bare boolean result", value)]


def test_every_rule_is_in_the_committed_notebooks_check():
    faults = [nbformat.v4.new_output("error", ename="E", evalue="e", traceback=[]), stream("stdout", "Traceback (most "
              "recent call last):\n"), stream("stderr", "\n"), stream("stdout", "\x1b[0m"), stream("stdout", "/tmp/x"),
              result("True")]  # fmt: skip
    found = {what for _, what, _ in output_problems(notebook_with(*faults))}
    assert len(found) == len(OUTPUT_RULES) == 6


def test_a_missing_or_mismatched_kernelspec_is_caught(tmp_path):
    spec = {"name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python"}
    with_spec = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("1")], metadata={"kernelspec": spec})
    script = tmp_path / "n.py"
    jupytext.write(with_spec, script, fmt="py:percent")
    assert "kernelspec:" in script.read_text()
    assert kernelspec_problems(with_spec, jupytext.read(script)) == []

    bare = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("1")])
    jupytext.write(bare, script, fmt="py:percent")
    [problem] = kernelspec_problems(with_spec, jupytext.read(script))
    assert "no kernelspec" in problem and ".py jupytext header" in problem
    [problem] = kernelspec_problems(bare, None)
    assert "no kernelspec" in problem and ".ipynb metadata" in problem

    other = dict(spec, name="ddpg", display_name="DDPG venv")
    jupytext.write(nbformat.v4.new_notebook(metadata={"kernelspec": other}), script, fmt="py:percent")
    [problem] = kernelspec_problems(with_spec, jupytext.read(script))
    assert problem.startswith("the kernelspecs differ") and "DDPG venv" in problem
