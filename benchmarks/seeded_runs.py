"""Seeded short runs of twelve configurations: every return and a hash of every network's weights.

Made to check that a change to the package keeps its numbers: run it on a checkout from
before the change and on one from after, on the same machine, and compare the two files
(``--compare``). It runs against whichever ``ddpg_tf`` comes first on ``sys.path``, so
a checkout from before ``ddpg_tf.algorithms.factory`` works too (its ``DDPGAgent`` takes every option).

    PYTHONPATH=OLD_CHECKOUT python benchmarks/seeded_runs.py /tmp/before.json
    python benchmarks/seeded_runs.py /tmp/after_core.json --kind core
    python benchmarks/seeded_runs.py /tmp/after_fast.json --kind fast
    python benchmarks/seeded_runs.py --compare /tmp/before.json /tmp/after_core.json /tmp/after_fast.json

``--kind core`` builds the readable agents, ``--kind fast`` their ``ddpg_tf.fast`` twins. The
readable agents act through TensorFlow between grouped updates, where the fast agents (and
the package before ``ddpg_tf.fast``) act through a numpy copy of the actor, so the core's
grouped runs differ from those in the last bits and then in their course.
"""
import argparse
import hashlib
import json
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import ddpg_tf  # noqa: E402
from ddpg_tf import test_agent, train  # noqa: E402

TD3 = {"twin_critics": True, "target_policy_noise": 0.2, "policy_delay": 2}
CONFIGS = {
    "default": ({}, 1, "Pendulum-v1", 4),
    "grouped": ({}, 50, "Pendulum-v1", 5),
    "td3": (TD3, 1, "Pendulum-v1", 4),
    "td3_grouped": (TD3, 50, "Pendulum-v1", 5),
    "per": ({"prioritized_replay": True}, 1, "Pendulum-v1", 3),
    "per_grouped": ({"prioritized_replay": True}, 50, "Pendulum-v1", 4),
    "parameter": ({"noise_type": "parameter"}, 1, "Pendulum-v1", 3),
    "parameter_grouped": ({"noise_type": "parameter"}, 50, "Pendulum-v1", 4),
    "ou": ({"noise_type": "ou", "noise_decay": 0.9}, 1, "Pendulum-v1", 3),
    "cooling_2d": ({"hidden_units": (64, 64)}, 1, "cooling", 3),
    "split_grouped": ({"split_action_gradient": True}, 50, "Pendulum-v1", 4),
    "weight_decay_layer_norm": ({"critic_weight_decay": 0.01, "layer_norm": True, "final_layer_init": 3e-3}, 1,
                                "Pendulum-v1", 3),
}

def make_env(name):
    return ddpg_tf.DataCentreCoolingEnv() if name == "cooling" else gym.make(name)

def make(env, kind, hp):
    if not hasattr(ddpg_tf, "make_agent"):  # the code before the change
        return ddpg_tf.DDPGAgent.from_env(env, **hp)
    return ddpg_tf.make_agent(env, fast=(kind == "fast"), **hp)

def digest(agent):
    h = hashlib.sha256()
    for _, model in sorted(agent.networks().items()):
        for w in model.get_weights():
            h.update(np.ascontiguousarray(w).tobytes())
    return h.hexdigest()[:16]

def compare(before: str, *afters: str) -> None:
    reference = json.loads(Path(before).read_text())
    for after in afters:
        runs = json.loads(Path(after).read_text())
        for name, run in runs.items():
            verdict = "identical" if run == reference.get(name) else "DIFFERENT"
            verdict = verdict if name in reference else "no reference"
            print(f"{Path(after).name:24s} {name:26s} {verdict} (weights {run['weights']})")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", nargs="?", help="where to write the runs (JSON)")
    parser.add_argument("--kind", choices=["core", "fast"], default="core")
    parser.add_argument("--only", help="comma-separated configuration names")
    parser.add_argument("--compare", nargs="+", metavar="FILE", help="compare runs with the first file's")
    args = parser.parse_args()
    if args.compare:
        compare(*args.compare)
        return
    kind, only = args.kind, args.only.split(",") if args.only else list(CONFIGS)
    results = {}
    for name in only:
        hp, every, env_name, episodes = CONFIGS[name]
        if kind == "core" and name == "split_grouped":
            continue
        env = make_env(env_name)
        agent = make(env, kind, {"seed": 0, **hp})
        history = train(agent, env, episodes, seed=0, update_every=every, verbose=False)
        tests = test_agent(agent, env, 2, seed=10_000, verbose=False)
        results[name] = {"train": [float(r) for r in history], "test": tests, "weights": digest(agent)}
        print(name, type(agent).__name__, results[name], flush=True)
    Path(args.out).write_text(json.dumps(results, indent=1))

if __name__ == "__main__":
    main()
