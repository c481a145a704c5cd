"""The trained agents of the published-budget runs, their critics' bias measured as the TD3 paper does.

``published_budgets.py`` leaves each finished run's last checkpoint under
``runs/published/<preset>/seed<k>/`` (not committed: only the machine that trained has
them). This script restores each trained agent and measures, from ``--states`` start
states with ``--rollouts`` rollouts each (LunarLander's engines scatter at random, so one
rollout per state is not the policy's value):

* the smaller of TD3's two online critics at the online actor's action (``twin_min_*``:
  the minimum the Bellman target takes, though the target takes it over the target
  networks) and critic 1's, against the noise-free policy's true discounted return;
* for TD3, also the return of the smoothed policy (target smoothing's noise on the
  actions), whose value the smoothed target teaches: their gap is the underestimate that
  smoothing makes by construction.

Box2D's states cannot be set from an observation, so replayed states are out of reach
here; notebook 10 measures at replayed states on Pendulum. One small JSON file per run,
in ``benchmarks/results/published_bias/``; notebook 11 reads them.

    python benchmarks/final_bias.py                       # every finished run not yet measured
    python benchmarks/final_bias.py --presets zoo-td3-LunarLanderContinuous --redo
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from ddpg_tf.experiments.presets import PRESETS, preset  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
CHECKPOINTS = Path("runs") / "published"
START_SEEDS = 70_000  # start states none of the runs trained, evaluated or tested on


def measure(name: str, seed: int, checkpoint: Path, states: int = 20, rollouts: int = 10, horizon: int = 1000,
            **changes: Any) -> dict[str, Any]:  # fmt: skip
    """The bias of one trained agent (restored from ``checkpoint``) from ``states`` start states.

    ``changes`` are the hyperparameters the run changed from the preset (tests' small networks).
    """
    from ddpg_tf.analysis.bias import estimate_and_return
    from ddpg_tf.checkpoints import load_checkpoint

    chosen = preset(name)
    env = chosen.make_env()
    agent = chosen.make_agent(env, seed=seed, **changes)
    progress = load_checkpoint(agent, checkpoint)
    env.close()
    if progress is None:
        raise FileNotFoundError(f"no checkpoint in {checkpoint}")
    start = time.perf_counter()
    measured = estimate_and_return(agent, chosen.env_id, range(START_SEEDS, START_SEEDS + states), horizon,
                                   chosen.env_kwargs, rollouts=rollouts,
                                   smoothed=agent.config.target_policy_noise > 0)  # fmt: skip
    return {"preset": name, "seed": seed, "states": states, "rollouts": rollouts, "horizon": horizon,
            "episodes_trained": len(progress["rewards"]), "seconds": time.perf_counter() - start, **measured}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--presets", nargs="+", default=[n for n in PRESETS if n.startswith("zoo-")],
                        choices=list(PRESETS))  # fmt: skip
    parser.add_argument("--states", type=int, default=20)
    parser.add_argument("--rollouts", type=int, default=10)
    parser.add_argument("--redo", action="store_true", help="measure again runs already measured")
    args = parser.parse_args()
    out = RESULTS / "published_bias"
    out.mkdir(parents=True, exist_ok=True)
    for name in args.presets:
        for finished in sorted((RESULTS / "published").glob(f"{name}-seed*.json")):
            seed = json.loads(finished.read_text())["seed"]
            target = out / finished.name
            if target.exists() and not args.redo:
                continue
            record = measure(name, seed, CHECKPOINTS / name / f"seed{seed}", args.states, args.rollouts)
            target.write_text(json.dumps(record))
            smoothing = f", smoothing gap {record['smoothing_gap']:+.1f}" if "smoothing_gap" in record else ""
            print(f"{name} seed {seed}: smaller online twin {record['twin_min_estimate']:+.1f}, critic 1 "
                  f"{record['estimate']:+.1f}, true return {record['return']:+.1f}: bias {record['twin_min_bias']:+.1f}"
                  f"{smoothing} ({record['seconds']:.0f} s)", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
