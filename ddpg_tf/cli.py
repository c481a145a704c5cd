"""Command line: ``python -m ddpg_tf train ...`` and ``python -m ddpg_tf test ...``."""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Sequence
from pathlib import Path


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m ddpg_tf", description="Train and test DDPG agents.")
    commands = parser.add_subparsers(dest="command", required=True)

    train = commands.add_parser("train", help="train an agent, plot its rewards, save it, test it")
    train.add_argument("--env", default="Pendulum-v1", help="gymnasium environment id (default: Pendulum-v1)")
    train.add_argument("--episodes", type=int, default=200, help="training episodes (default: 200)")
    train.add_argument("--max-steps", type=int, default=None,
                       help="steps per episode at most (default: the environment's time limit, 200 for Pendulum)")
    train.add_argument("--batch-size", type=int, default=64, help="minibatch size (default: 64)")
    train.add_argument("--update-every", type=int, default=1,
                       help="do N gradient steps every N env steps in one call (default: 1, the tutorial's)")
    train.add_argument("--warmup-steps", type=int, default=0, help="random actions first (default: 0)")
    train.add_argument("--noise-stddev", type=float, default=0.2, help="exploration noise (default: 0.2)")
    train.add_argument("--seed", type=int, default=None, help="seed for the agent and the environment")
    train.add_argument("--test-episodes", type=int, default=5, help="noise-free episodes after training")
    train.add_argument("--checkpoint-every", type=int, default=0,
                       help="checkpoint to OUT/checkpoint every N episodes (and on Ctrl-C); 0: off (default)")
    train.add_argument("--resume", action="store_true", help="continue from OUT/checkpoint")
    train.add_argument("--logdir", type=Path, default=None,
                       help="write TensorBoard logs there (return, losses, mean Q, noise); view with make tensorboard")
    train.add_argument("--out", type=Path, default=Path("runs/pendulum"), help="output folder (default: runs/pendulum)")
    train.add_argument("--env-kwargs", type=json.loads, default={},
                       help='extra gymnasium.make arguments as JSON, e.g. \'{"continuous": true}\'')

    test = commands.add_parser("test", help="run noise-free episodes with a saved agent")
    test.add_argument("agent", type=Path, help="folder written by DDPGAgent.save (e.g. runs/pendulum/agent)")
    test.add_argument("--env", default="Pendulum-v1", help="gymnasium environment id")
    test.add_argument("--episodes", type=int, default=5)
    test.add_argument("--max-steps", type=int, default=None, help="default: the environment's time limit")
    test.add_argument("--seed", type=int, default=None)
    test.add_argument("--env-kwargs", type=json.loads, default={})
    return parser  # fmt: skip


def _episode_limit(env, requested: int | None) -> int:  # noqa: ANN001 - any gymnasium env
    """The requested limit, else the environment's own time limit (Pendulum: 200), else 1000."""
    if requested is not None:
        return requested
    spec = getattr(env, "spec", None)
    return spec.max_episode_steps if spec is not None and spec.max_episode_steps else 1000


def _checkpointing(args: argparse.Namespace) -> dict:
    if not (args.checkpoint_every or args.resume):
        return {}
    return {"checkpoint_dir": args.out / "checkpoint", "checkpoint_every": args.checkpoint_every or 10,
            "resume": args.resume}  # fmt: skip


def _run_train(args: argparse.Namespace) -> None:
    import gymnasium as gym

    from ddpg_tf import DDPGAgent, plot_rewards, test_agent, train

    args.out.mkdir(parents=True, exist_ok=True)
    env = gym.make(args.env, **args.env_kwargs)
    args.max_steps = _episode_limit(env, args.max_steps)
    agent = DDPGAgent.from_env(env, noise_stddev=args.noise_stddev, seed=args.seed)
    print(f"Training DDPG on {args.env} for {args.episodes} episodes (seed {args.seed})", flush=True)
    start = time.perf_counter()
    history = train(agent, env, args.episodes, args.max_steps, args.batch_size, seed=args.seed,
                    update_every=args.update_every, warmup_steps=args.warmup_steps, logdir=args.logdir,
                    **_checkpointing(args))  # fmt: skip
    train_seconds = time.perf_counter() - start
    plot_path = args.out / "ddpg_training.png"
    plot_rewards(history, plot_path, title=f"DDPG Training on {args.env}")
    agent.save(args.out / "agent")
    print(f"Trained in {train_seconds:.0f} s; plot: {plot_path}; agent: {args.out / 'agent'}", flush=True)
    test_seed = None if args.seed is None else 10_000 + args.seed  # episodes unseen in training
    test_rewards = test_agent(agent, env, args.test_episodes, args.max_steps, seed=test_seed)
    summary = {
        "env": args.env, "env_kwargs": args.env_kwargs, "episodes": args.episodes, "max_steps": args.max_steps,
        "batch_size": args.batch_size, "update_every": args.update_every, "warmup_steps": args.warmup_steps,
        "noise_stddev": args.noise_stddev, "seed": args.seed, "train_seconds": train_seconds,
        "train_rewards": history, "test_rewards": test_rewards,
    }  # fmt: skip
    (args.out / "results.json").write_text(json.dumps(summary, indent=2) + "\n")
    if test_rewards:
        print(f"Mean test reward over {len(test_rewards)} episodes: {sum(test_rewards) / len(test_rewards):.2f}")


def _run_test(args: argparse.Namespace) -> None:
    import gymnasium as gym

    from ddpg_tf import DDPGAgent, test_agent

    agent = DDPGAgent.load(args.agent)
    env = gym.make(args.env, **args.env_kwargs)
    test_agent(agent, env, args.episodes, _episode_limit(env, args.max_steps), seed=args.seed)


def main(argv: Sequence[str] | None = None) -> None:
    args = _parser().parse_args(argv)
    if args.command == "train":
        _run_train(args)
    else:
        _run_test(args)
