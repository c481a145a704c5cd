"""The speed benchmarks' bookkeeping: what they count and when they stop (nothing here is timed)."""

import sys
from pathlib import Path

import gymnasium as gym
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
import input_staging  # noqa: E402
import profile_step  # noqa: E402
import speed  # noqa: E402

from ddpg_tf import DDPGAgent, train  # noqa: E402


def test_warmup_lasts_until_a_batch_is_stored_and_updates_have_run():
    for batch in (64, 256, 1024):
        episodes = speed.warmup_episodes(batch)
        assert episodes * 200 > batch  # updates begin inside the warm-up, not in the timed part
        assert (episodes - 1) * 200 <= batch  # and it is no longer than that


def test_stop_when_learned_ends_the_run_at_the_first_good_average():
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, hidden_units=(8,), seed=0)
    stop = speed.StopWhenLearned(start=0.0, threshold=-1e9, window=3)
    with pytest.raises(speed._Learned):
        train(agent, env, 10, max_steps=20, verbose=False, callbacks=[stop])
    assert stop.episodes == 3  # the first episode with a 3-episode average
    assert stop.seconds is not None and stop.seconds > 0

    never = speed.StopWhenLearned(start=0.0, threshold=0.0, window=2)  # Pendulum's returns are below 0
    history = train(DDPGAgent.from_env(env, hidden_units=(8,), seed=0), env, 3, max_steps=20, verbose=False,
                    callbacks=[never])  # fmt: skip
    assert len(history) == 3 and never.seconds is None


@pytest.mark.parametrize(
    ("name", "kind"),
    [("MatMul.157", "matrix multiplies"), ("MatMul_1.26", "matrix multiplies"),
     ("maximum_dot_fusion.6", "matrix multiplies"), ("concat.24", "concatenations"), ("copy.14", "copies"),
     ("multiply_add_fusion.27", "element-wise fusions (Adam, soft updates, activations, losses)"),
     ("wrapped_tanh", "element-wise fusions (Adam, soft updates, activations, losses)"),
     ("slice.3", "other operations")],
)  # fmt: skip
def test_profile_kinds(name, kind):
    assert profile_step.kind_of(name) == kind


def test_profile_breakdown_splits_each_call_and_counts_only_operations_inside_programs():
    def event(name, ts, dur):
        return {"name": name, "ts": ts, "dur": dur, "ph": "X"}

    events = [
        event("TFE_Py_ExecuteCancelable", 100, 900), event(profile_step.PROGRAM, 200, 700),
        event("MatMul.1", 250, 300), event("end: MatMul.1", 540, 10), event("SlinkyThreadPool::Await", 300, 100),
        event("add_fusion.2", 600, 100), event("ThunkExecutor::Execute", 210, 680),
        event("TFE_Py_ExecuteCancelable", 2100, 900), event(profile_step.PROGRAM, 2200, 700),
        event("MatMul.1", 2300, 500),
        event("copy.9", 1500, 50),  # between the calls: not part of either program
    ]  # fmt: skip
    result = profile_step.breakdown(events, per_call_s=2e-3, steps=1)
    assert result["calls"] == 2
    assert result["XLA program (ms)"] == pytest.approx(0.7)
    assert result["TensorFlow runtime and XLA launch (ms)"] == pytest.approx(0.2)
    assert result["Python (ms)"] == pytest.approx(1.1)
    inside = result["inside the program, summed over threads (ms)"]
    assert inside["matrix multiplies"] == pytest.approx(0.4)  # (300 + 500) us over 2 calls; Await and end: skipped
    assert inside["element-wise fusions (Adam, soft updates, activations, losses)"] == pytest.approx(0.05)
    assert "copies" not in inside
    assert result["operations per call"] == pytest.approx(1.5)


def test_interleaved_rounds_start_with_the_next_setting_and_keep_every_round():
    calls = []

    def measure(name, value):
        def run():
            calls.append(name)
            return value + len(calls)  # a drifting machine: later calls measure higher
        return run

    timed = speed.interleaved({"a": measure("a", 0.0), "b": measure("b", 100.0), "c": measure("c", 200.0)}, rounds=3)
    assert calls == ["a", "b", "c", "b", "c", "a", "c", "a", "b"]  # none is always first
    assert timed["a"]["rounds"] == [1.0, 6.0, 8.0] and timed["a"]["best"] == 8.0
    assert speed.interleaved({"a": measure("a", 0.0)}, rounds=2, best=min)["a"]["best"] == 10.0


def test_input_staging_times_each_case_in_turn_and_in_blocks_after_a_warm_up():
    order = []
    calls = {"a": lambda: order.append("a"), "b": lambda: order.append("b")}
    timed = input_staging.in_turn(calls, calls_each=5, warmup=2)
    assert order == ["a", "b"] * 7  # one call each in turn, warm-up included
    assert {name: t["calls"] for name, t in timed.items()} == {"a": 5, "b": 5}
    order.clear()
    blocked = input_staging.in_blocks(calls, blocks_each=2, block=12)
    assert order == ["a"] * 12 + ["b"] * 12 + ["a"] * 12 + ["b"] * 12  # blocks alternate
    assert {name: t["calls"] for name, t in blocked.items()} == {"a": 4, "b": 4}  # 10 of each block untimed
    assert all(t["median_ms"] >= 0 for t in blocked.values())
