"""A static guard on the suite's time: every long run in a notebook or solution shrinks in quick mode.

``make test`` runs every notebook, exercise and solution under nbval with ``DDPG_QUICK=1``; one
training call written with its full budget (``train(agent, env, 200)``) would cost minutes there,
and no test would fail, only the time report at the end of ``make test`` would grow. This reads
the ``.py`` files (no kernel, no TensorFlow) and asks that every episode or step count of a
training call, and every constant named for one, is either small or goes through
``budget(full, quick)`` with a smaller quick value.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SOURCES = sorted([*ROOT.glob("notebooks/[0-9]*.py"), *ROOT.glob("solutions/[0-9]*.py")])
TRAINING_CALLS = {"train", "train_for_steps", "train_and_test", "run_preset", "final_test_return", "sweep"}
COUNT_ARGUMENTS = {"num_episodes", "episodes", "steps", "total_steps", "max_total_steps"}
POSITIONAL_EPISODES = {"train": 2}  # train(agent, env, num_episodes, ...)
MOST_EPISODES, MOST_STEPS = 5, 300  # what a check cell may run in full and quick mode alike


def literal_count(node: ast.AST) -> int | None:
    """The whole number a node spells (``200``, ``10 ** 9``), or None for a name, a call or anything else."""
    if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Pow, ast.Mult)):
        left, right = literal_count(node.left), literal_count(node.right)
        if left is None or right is None:
            return None
        return left**right if isinstance(node.op, ast.Pow) else left * right
    if isinstance(node, ast.Constant) and isinstance(node.value, int) and not isinstance(node.value, bool):
        return node.value
    return None


def too_long(name: str, value: int) -> bool:
    limit = MOST_STEPS if "step" in name else MOST_EPISODES
    return value > limit and value != 10**9  # 10 ** 9 episodes: "until the step budget ends"


def unshrunk_runs(source: str) -> list[str]:
    """Each long count in ``source`` that quick mode would run at full length, as ``line: text``."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call):
            called = getattr(node.func, "id", None) or getattr(node.func, "attr", None)
            if called == "budget" and len(node.args) == 2:
                full, quick = (literal_count(arg) for arg in node.args)
                if full is not None and quick is not None and quick > full:
                    found.append(f"{node.lineno}: {ast.unparse(node)} (quick larger than full)")
            if called not in TRAINING_CALLS:
                continue
            counts = [(k.arg, k.value) for k in node.keywords if k.arg in COUNT_ARGUMENTS]
            position = POSITIONAL_EPISODES.get(called)
            if position is not None and len(node.args) > position:
                counts.append(("num_episodes", node.args[position]))
            for name, value in counts:
                count = literal_count(value)
                if count is not None and too_long(name, count):
                    found.append(f"{node.lineno}: {ast.unparse(node)[:80]} ({name}={count} in quick mode too)")
        elif isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
            name = node.targets[0].id
            count = literal_count(node.value)
            if name.isupper() and ("EPISODE" in name or "STEP" in name) and count is not None and too_long(name, count):
                found.append(f"{node.lineno}: {name} = {count} (use budget(full, quick))")
    return found


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_every_long_run_shrinks_in_quick_mode(path):
    found = unshrunk_runs(path.read_text())
    assert not found, found


def test_the_guard_finds_a_full_length_run():
    assert unshrunk_runs("train(agent, env, 200)") and unshrunk_runs("train(agent, env, num_episodes=50)")
    assert unshrunk_runs("EPISODES = 100") and unshrunk_runs("train_for_steps(e, {}, {}, steps=20_000)")
    assert unshrunk_runs("N = budget(3, 30)")  # a quick budget larger than the full one
    assert not unshrunk_runs("train(agent, env, budget(200, 3))") and not unshrunk_runs("EPISODES = budget(100, 4)")
    assert not unshrunk_runs("train(agent, env, 10 ** 9, max_total_steps=STEPS)") and not unshrunk_runs("SEED = 100")
