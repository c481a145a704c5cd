"""ddpg_tf.course.load_or_run: a notebook's long comparison runs once, and an interrupted one goes on."""

import json

import pytest

from ddpg_tf.course import load_or_run


@pytest.fixture
def full_mode(monkeypatch):
    monkeypatch.setenv("DDPG_QUICK", "0")


def test_an_interrupted_comparison_goes_on_from_its_finished_runs(tmp_path, full_mode, capsys):
    path, settings, calls, stops = tmp_path / "runs.json", {"steps": 10}, [], ["b"]

    def run_one(key):
        if key in stops:
            stops.remove(key)
            raise TimeoutError("the cell's time limit, during the second run")
        calls.append(key)
        return {"value": key * 2}

    with pytest.raises(TimeoutError):
        load_or_run(path, settings, ["a", "b", "c"], run_one, lambda key, run: None)
    assert list(json.loads(path.read_text())["runs"]) == ["a"]  # saved as it finished
    runs = load_or_run(path, settings, ["a", "b", "c"], run_one, lambda key, run: None)
    assert calls == ["a", "b", "c"] and runs == {key: {"value": key * 2} for key in "abc"}
    assert "going on from" in capsys.readouterr().out

    reported = []
    again = load_or_run(path, settings, ["a", "b", "c"], run_one, lambda key, run: reported.append(key))
    assert again == runs and calls == ["a", "b", "c"] and reported == ["a", "b", "c"]  # nothing trained again
    assert "reusing" in capsys.readouterr().out


def test_other_settings_train_again(tmp_path, full_mode):
    path, calls = tmp_path / "runs.json", []
    run_one = lambda key: calls.append(key) or {"value": 1}  # noqa: E731
    load_or_run(path, {"steps": 10}, ["a"], run_one, lambda key, run: None)
    load_or_run(path, {"steps": 20}, ["a"], run_one, lambda key, run: None)
    assert calls == ["a", "a"]
