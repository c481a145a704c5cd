"""The exercises are generated from the solutions, and their check cells judge fairly."""

import subprocess
import sys
from pathlib import Path

import pytest

from ddpg_tf.exercise import agents_made, check, is_done

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
from make_exercises import strip_solutions  # noqa: E402


def test_committed_exercises_are_generated_from_the_current_solutions():
    result = subprocess.run([sys.executable, "tools/make_exercises.py", "--check"], cwd=ROOT,
                            capture_output=True, text=True, timeout=120)  # fmt: skip
    assert result.returncode == 0, result.stdout + result.stderr


def test_every_solution_has_its_exercise():
    solutions = {p.name for p in (ROOT / "solutions").glob("[0-9]*.py")}
    exercises = {p.name for p in (ROOT / "exercises").glob("[0-9]*.py")}
    assert solutions == exercises


def test_solution_blocks_become_placeholders_at_their_indentation():
    source = "def f(x):\n    ### BEGIN SOLUTION\n    return x + 1\n    ### END SOLUTION\n\nprint(f)"
    assert strip_solutions(source) == (
        "def f(x):\n    # YOUR CODE HERE\n    raise NotImplementedError()\n\nprint(f)"
    )


@pytest.mark.parametrize(
    "source",
    ["### END SOLUTION", "### BEGIN SOLUTION\nx = 1", "### BEGIN SOLUTION\n### BEGIN SOLUTION"],
)
def test_unbalanced_markers_are_an_error(source):
    with pytest.raises(ValueError):
        strip_solutions(source)


def test_check_reports_each_outcome_in_one_line(capsys):
    def unfinished():
        raise NotImplementedError()

    def wrong():
        raise AssertionError("expected 3")  # a bare assert would get pytest's rewritten message

    assert check("task 1", lambda: None) is True
    assert check("task 2", unfinished) is False
    assert check("task 3", wrong) is False
    assert check("task 4", lambda: 1 / 0) is False
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "[correct] task 1"
    assert lines[1].startswith("[not done yet] task 2")
    assert lines[2] == "[not right yet] task 3: expected 3"
    assert lines[3].startswith("[error] task 4: ZeroDivisionError")
    assert is_done(lambda: None) and not is_done(unfinished)


def test_agents_made_records_every_agent_built_in_the_block_and_then_lets_go():
    import gymnasium as gym

    import ddpg_tf
    from ddpg_tf.agent import DDPGAgent

    original = DDPGAgent.__init__
    with agents_made() as made:
        direct = DDPGAgent(3, 1, 2.0, hidden_units=(4,), seed=0, actor_lr=0.05)
        built = ddpg_tf.DDPGAgent.from_env(gym.make("Pendulum-v1"), hidden_units=(4,), seed=1)
    assert made == [direct, built] and made[0].hyperparameters["actor_lr"] == 0.05
    assert DDPGAgent.__init__ is original
    DDPGAgent(3, 1, 2.0, hidden_units=(4,))
    assert len(made) == 2, "an agent built after the block is not recorded"
    with pytest.raises(ValueError), agents_made():
        DDPGAgent(0, 1, 2.0)
    assert DDPGAgent.__init__ is original, "the class is restored when the block raises"
