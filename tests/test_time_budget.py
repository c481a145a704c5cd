"""tools/time_budget.py: the report that ends make test, from the test reports' durations."""

from types import SimpleNamespace

import pytest

from tools.time_budget import SUITE_SECONDS, TEST_SECONDS, summary
from tools.time_budget import test_seconds as seconds_per_test


def test_a_tests_phases_are_summed_and_the_slow_ones_listed_slowest_first():
    reports = [SimpleNamespace(nodeid="a", duration=1.0), SimpleNamespace(nodeid="a", duration=TEST_SECONDS),
               SimpleNamespace(nodeid="b", duration=2.0), SimpleNamespace(nodeid="c", duration=TEST_SECONDS + 5)]
    seconds = seconds_per_test(reports)
    assert seconds == {"a": TEST_SECONDS + 1.0, "b": 2.0, "c": TEST_SECONDS + 5}
    lines = summary(SUITE_SECONDS + 30, seconds, workers=2)
    assert "over by 30 s" in lines[0] and "2 of 3 tests over" in lines[0]
    assert [line.split()[-1] for line in lines[1:3]] == ["c", "a"]
    assert "(within)" in summary(SUITE_SECONDS - 1, {"b": 2.0}, workers=1)[0]


def test_the_report_sums_test_time_by_file_largest_first():
    from tools.time_budget import by_file

    seconds = {"tests/a.py::x": 1.0, "tests/a.py::y[1]": 2.0, "nb/b.ipynb::Cell 0": 5.0, "tests/c.py::z": 0.5}
    assert list(by_file(seconds).items()) == [("nb/b.ipynb", (5.0, 1)), ("tests/a.py", (3.0, 2)),
                                              ("tests/c.py", (0.5, 1))]  # fmt: skip
    lines = summary(10.0, seconds, workers=1)
    assert lines[-3:] == ["     5.0 s     1 tests  nb/b.ipynb", "     3.0 s     2 tests  tests/a.py",
                          "     0.5 s     1 tests  tests/c.py"]  # fmt: skip


# Where XLA compiles: the suite's largest cost is compiling, so it compiles only where that is what a test checks.
XLA_MARKED = {"tests/test_fast_agent.py", "tests/test_exercise_mutations.py", "tests/test_time_budget.py",
              "tests/test_training.py", "tests/test_policy_snapshot.py"}


def test_the_suite_compiles_with_xla_only_in_the_tests_marked_for_it():
    """A cheap guard against the compile time creeping back: a new ``pytest.mark.xla`` needs this list changed."""
    import ast
    from pathlib import Path

    from ddpg_tf.hyperparameters import Hyperparameters

    root = Path(__file__).resolve().parent.parent
    marked = set()
    for path in sorted((root / "tests").glob("test_*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Attribute) and node.attr == "xla" and ast.unparse(node) == "pytest.mark.xla":
                marked.add(path.relative_to(root).as_posix())
    assert marked == XLA_MARKED
    assert Hyperparameters().jit_compile is False  # conftest.py's default, here in an unmarked test


@pytest.mark.xla
def test_a_test_marked_xla_gets_a_learners_default():
    from ddpg_tf.hyperparameters import Hyperparameters

    assert Hyperparameters().jit_compile is True


def test_the_default_of_jit_compile_comes_from_the_environment(monkeypatch):
    from ddpg_tf.hyperparameters import JIT_COMPILE_VARIABLE, Hyperparameters

    monkeypatch.delenv(JIT_COMPILE_VARIABLE)
    assert Hyperparameters().jit_compile is True  # a learner's default: no variable set
    monkeypatch.setenv(JIT_COMPILE_VARIABLE, "0")
    assert Hyperparameters().jit_compile is False and Hyperparameters(jit_compile=True).jit_compile is True
    monkeypatch.setenv(JIT_COMPILE_VARIABLE, "false")
    with pytest.raises(ValueError, match="DDPG_TF_JIT_COMPILE must be 0 or 1, got 'false'"):
        Hyperparameters()
