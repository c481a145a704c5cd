"""Command line: ``python -m ddpg_tf train ...``, ``... test ...`` and ``... sweep ...``."""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from ddpg_tf.hyperparameters import Hyperparameters, describe, field_choices, field_type

PROG = "python -m ddpg_tf"


def _count(minimum: int) -> Callable[[str], int]:
    """An argparse type: an integer of at least ``minimum``, checked when the command line is read."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}, got {value}")
        return value

    return parse


def _rhythm(text: str) -> int | str:
    """An argparse type for ``--update-every``: a count of steps, or ``episode``."""
    return "episode" if text == "episode" else _count(1)(text)


def _add_hyperparameter_flags(parser: argparse.ArgumentParser) -> None:
    """One flag per ``Hyperparameters`` field (the seed is the command's own --seed), with its meaning and default."""
    group = parser.add_argument_group("agent hyperparameters (DDPGAgent keyword arguments)")
    defaults = Hyperparameters.defaults()
    for field in dataclasses.fields(Hyperparameters):
        if field.name == "seed":
            continue
        default = defaults[field.name]
        flag = "--" + field.name.replace("_", "-")
        text = f"{describe(field.name)} (default: {_shown(default)})"
        if isinstance(default, bool):
            group.add_argument(flag, action=argparse.BooleanOptionalAction, default=default, help=text)
        elif isinstance(default, tuple):
            group.add_argument(flag, type=_count(1), nargs="+", default=list(default), metavar="UNITS", help=text)
        elif field_choices(field.name):
            group.add_argument(flag, choices=field_choices(field.name), default=default, help=text)
        else:
            group.add_argument(flag, type=field_type(field.name), default=default, help=text)


def _shown(value: object) -> str:
    return " ".join(str(v) for v in value) if isinstance(value, tuple) else str(value)


def _hyperparameters(args: argparse.Namespace) -> dict:
    """The DDPGAgent keyword arguments given on the command line, as the dataclass names them."""
    return {name: getattr(args, name) for name in Hyperparameters.names() if name != "seed"}


def _parser() -> argparse.ArgumentParser:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--debug", action="store_true", help="show the Python traceback of an error")
    parser = argparse.ArgumentParser(prog=PROG, description="Train and test DDPG agents.", parents=[common])
    commands = parser.add_subparsers(dest="command", required=True)

    train = commands.add_parser("train", help="train an agent, plot its rewards, save it, test it", parents=[common])
    train.add_argument("--env", default="Pendulum-v1", help="gymnasium environment id (default: Pendulum-v1)")
    train.add_argument("--episodes", type=_count(1), default=200, help="training episodes (default: 200)")
    train.add_argument("--max-steps", type=_count(1), default=None,
                       help="steps per episode at most (default: the environment's time limit, 200 for Pendulum)")
    train.add_argument("--batch-size", type=_count(1), default=64, help="minibatch size (default: 64)")
    train.add_argument("--update-every", type=_rhythm, default=1,
                       help="do N gradient steps every N env steps in one call (default: 1, the tutorial's); "
                            "episode: after each episode, as many as it had steps")
    train.add_argument("--core", action="store_true",
                       help="train the readable agent of ddpg_tf/agent.py (or td3.py) instead of its fast twin "
                            "of ddpg_tf/fast/, which gives the same losses and weights faster (default: fast)")
    train.add_argument("--warmup-steps", type=_count(0), default=0, help="random actions first (default: 0)")
    train.add_argument("--seed", type=int, default=None, help="seed for the agent and the environment")
    train.add_argument("--test-episodes", type=_count(0), default=5,
                       help="noise-free episodes after training (default: 5)")
    train.add_argument("--eval-every", type=_count(1), default=None,
                       help="every N episodes, noise-free evaluation episodes on a separate environment (default: off)")
    train.add_argument("--eval-episodes", type=_count(1), default=5, help="episodes per evaluation (default: 5)")
    train.add_argument("--checkpoint-every", type=_count(0), default=0,
                       help="checkpoint to OUT/checkpoint every N episodes (and on Ctrl-C); 0: off (default)")
    train.add_argument("--resume", action="store_true",
                       help="continue from OUT/checkpoint if one is there (it says so); if none is, say so and "
                       "start a new run that checkpoints there")
    train.add_argument("--logdir", type=Path, default=None,
                       help="write TensorBoard logs there (return, losses, mean Q, noise); view with make tensorboard")
    train.add_argument("--out", type=Path, default=Path("runs/pendulum"), help="output folder (default: runs/pendulum)")
    train.add_argument("--env-kwargs", type=json.loads, default={},
                       help='extra gymnasium.make arguments as JSON, e.g. \'{"continuous": true}\'')
    train.add_argument("--no-gif", dest="gif", action="store_false",
                       help="skip the GIF of a noise-free episode written beside the plot")
    train.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                       help="progress bar on stderr (default: only when stderr is a terminal)")
    _add_hyperparameter_flags(train)

    sweep = commands.add_parser("sweep", help="vary one hyperparameter at a time over seeds; plot the final returns",
                                parents=[common])
    sweep.add_argument("--param", dest="params", action="append", type=_sweep_values, required=True,
                       metavar="NAME=V1,V2,...", help="a DDPGAgent hyperparameter and its values (repeatable), "
                       "e.g. --param actor_lr=0.0001,0.001,0.01 --param tau=0.001,0.005,0.05; names: "
                       + ", ".join(name for name in Hyperparameters.names() if name != "seed"))
    sweep.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2], help="seeds per value (default: 0 1 2)")
    sweep.add_argument("--env", default="Pendulum-v1", help="gymnasium environment id (default: Pendulum-v1)")
    sweep.add_argument("--env-kwargs", type=json.loads, default={})
    sweep.add_argument("--episodes", type=_count(1), default=40, help="training episodes per trial (default: 40)")
    sweep.add_argument("--test-episodes", type=_count(1), default=5,
                       help="noise-free episodes per trial (default: 5)")
    sweep.add_argument("--update-every", type=_count(1), default=50, help="gradient steps per call (default: 50)")
    sweep.add_argument("--engine", choices=["local", "ray"], default="local",
                       help="local: trial after trial here; ray: Ray Tune (pip install -r requirements-ray.txt)")
    sweep.add_argument("--workers", type=_count(1), default=None,
                       help="local: run trials side by side in N processes, one core and one TensorFlow thread each "
                            "(default: one after the other in this process)")
    sweep.add_argument("--address", default=None,
                       help="Ray cluster to join, e.g. auto or ray://head:10001 (default: start Ray here)")
    sweep.add_argument("--cpus-per-trial", type=_count(1), default=1, help="cores Ray gives each trial (default: 1)")
    sweep.add_argument("--out", type=Path, default=Path("runs/sweep"), help="output folder (default: runs/sweep)")

    test = commands.add_parser("test", help="run noise-free episodes with a saved agent", parents=[common])
    test.add_argument("agent", type=Path, help="folder written by DDPGAgent.save (e.g. runs/pendulum/agent)")
    test.add_argument("--env", default="Pendulum-v1", help="gymnasium environment id")
    test.add_argument("--episodes", type=_count(1), default=5, help="test episodes (default: 5)")
    test.add_argument("--max-steps", type=_count(1), default=None, help="default: the environment's time limit")
    test.add_argument("--seed", type=int, default=None)
    test.add_argument("--env-kwargs", type=json.loads, default={})
    return parser  # fmt: skip


def _sweep_values(text: str) -> tuple[str, list]:
    """``actor_lr=0.0001,0.001`` -> ("actor_lr", [0.0001, 0.001]); words stay strings (noise_type=gaussian,ou)."""
    name, sep, values = text.partition("=")
    if not sep or not name or not values:
        raise argparse.ArgumentTypeError(f"expected NAME=V1,V2,..., got {text!r}")

    def parse(value: str) -> object:
        try:
            return json.loads(value)
        except json.JSONDecodeError:
            return value

    return name.strip(), [parse(value.strip()) for value in values.split(",")]


def _checkpointing(args: argparse.Namespace) -> dict:
    if not (args.checkpoint_every or args.resume):
        return {}
    folder = args.out / "checkpoint"
    resume = args.resume
    if resume and not _has_checkpoint(folder):
        print(f"--resume: no checkpoint in {folder}, so this is a new run (it checkpoints there)", flush=True)
        resume = False
    return {"checkpoint_dir": folder, "checkpoint_every": args.checkpoint_every or 10, "resume": resume}


def _has_checkpoint(folder: Path) -> bool:
    return (folder / "latest").exists() or any(folder.glob(".old-*"))


def _run_train(args: argparse.Namespace) -> None:
    import gymnasium as gym

    from ddpg_tf import make_agent, plot_rewards, test_agent, train
    from ddpg_tf.episodes import episode_limit

    env = gym.make(args.env, **args.env_kwargs)
    args.max_steps = episode_limit(env, args.max_steps)
    hyperparameters = _hyperparameters(args)
    agent = make_agent(env, fast=not args.core, seed=args.seed, **hyperparameters)
    args.out.mkdir(parents=True, exist_ok=True)
    print(f"Training DDPG on {args.env} for {args.episodes} episodes (seed {args.seed})", flush=True)
    start = time.perf_counter()
    history = train(agent, env, args.episodes, args.max_steps, args.batch_size, seed=args.seed,
                    update_every=args.update_every, warmup_steps=args.warmup_steps, logdir=args.logdir,
                    eval_every=args.eval_every, eval_episodes=args.eval_episodes,
                    progress=args.progress, **_checkpointing(args))  # fmt: skip
    train_seconds = time.perf_counter() - start
    plot_path = args.out / "ddpg_training.png"
    plot_rewards(history, plot_path, title=f"DDPG Training on {args.env}")
    agent.save(args.out / "agent")
    print(f"Trained in {train_seconds:.0f} s; plot: {plot_path}; agent: {args.out / 'agent'}", flush=True)
    if args.gif:
        _write_gif(agent, args, args.out / "episode.gif")
    test_seed = None if args.seed is None else 10_000 + args.seed  # episodes unseen in training
    test_rewards = test_agent(agent, env, args.test_episodes, args.max_steps, seed=test_seed)
    summary = {
        "env": args.env, "env_kwargs": args.env_kwargs, "episodes": args.episodes, "max_steps": args.max_steps,
        "batch_size": args.batch_size, "update_every": args.update_every, "warmup_steps": args.warmup_steps,
        "hyperparameters": agent.hyperparameters, "seed": args.seed, "train_seconds": train_seconds,
        "train_rewards": history, "evaluations": history.evaluations, "test_rewards": test_rewards,
    }  # fmt: skip
    (args.out / "results.json").write_text(json.dumps(summary, indent=2) + "\n")
    if test_rewards:
        print(f"Mean test reward over {len(test_rewards)} episodes: {sum(test_rewards) / len(test_rewards):.2f}")


def _write_gif(agent, args: argparse.Namespace, path: Path) -> None:  # noqa: ANN001 - a DDPGAgent
    """A noise-free episode beside the plot; a rendering failure (no OpenGL for MuJoCo) only warns."""
    import gymnasium as gym

    from ddpg_tf import record_episode

    try:
        env = gym.make(args.env, render_mode="rgb_array", **args.env_kwargs)
        seed = None if args.seed is None else 20_000 + args.seed
        total = record_episode(agent, env, path, args.max_steps, seed=seed, every=2)
        env.close()
    except Exception as error:  # noqa: BLE001 - the trained agent is saved; the GIF is a bonus
        print(f"No GIF: rendering {args.env} failed ({type(error).__name__}: {error})", flush=True)
        return
    print(f"GIF of a noise-free episode (total reward {total:.2f}): {path}", flush=True)


def _run_test(args: argparse.Namespace) -> None:
    import gymnasium as gym

    from ddpg_tf import test_agent
    from ddpg_tf.algorithms.factory import load_any_agent
    from ddpg_tf.episodes import episode_limit

    agent = load_any_agent(args.agent)
    env = gym.make(args.env, **args.env_kwargs)
    test_agent(agent, env, args.episodes, episode_limit(env, args.max_steps), seed=args.seed)


def _run_sweep(args: argparse.Namespace) -> None:
    from ddpg_tf.experiments.sweep import plot_sweep, summarise, sweep

    values = dict(args.params)
    settings = {"env_id": args.env, "env_kwargs": args.env_kwargs, "episodes": args.episodes,
                "test_episodes": args.test_episodes, "update_every": args.update_every}  # fmt: skip
    if args.engine == "ray":
        from ddpg_tf.experiments.tune import tune_sweep

        records = tune_sweep(values, args.seeds, address=args.address, cpus_per_trial=args.cpus_per_trial, **settings)
    else:
        records = sweep(values, args.seeds, workers=args.workers, **settings)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "sweep.json").write_text(json.dumps({"settings": settings, "engine": args.engine,
                                                     "records": records}, indent=1) + "\n")  # fmt: skip
    plot_sweep(records, f"Final test return on {args.env}, {args.episodes} episodes per trial").savefig(
        args.out / "sweep.png", dpi=100
    )
    print("| hyperparameter | value | final test return, mean ± std | seeds |\n|---|---|---|---|")
    for row in summarise(records):
        print(f"| {row['parameter']} | {row['value']} | {row['mean']:.1f} ± {row['std']:.1f} | {row['seeds']} |")
    print(f"Records: {args.out / 'sweep.json'}; plot: {args.out / 'sweep.png'}")


COMMANDS = {"train": _run_train, "sweep": _run_sweep, "test": _run_test}


def main(argv: Sequence[str] | None = None) -> None:
    """Run one command; a bad input ends it with one line ``python -m ddpg_tf: error: ...`` and exit status 1.

    ``--debug`` shows the traceback instead. Bad arguments end it as argparse does (status 2).
    """
    args = _parser().parse_args(argv)
    try:
        COMMANDS[args.command](args)
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        raise SystemExit(130) from None
    except Exception as error:  # noqa: BLE001 - the user gets the message; --debug gives the traceback
        if args.debug:
            raise
        print(f"{PROG}: error: {_message(error)}", file=sys.stderr)
        raise SystemExit(1) from None


def _message(error: Exception) -> str:
    """One line saying what went wrong, in the words of the library that found it."""
    text = " ".join(str(error).split()) or type(error).__name__
    try:
        import gymnasium

        if isinstance(error, gymnasium.error.Error):
            return f"{text} (gymnasium.make could not make that environment)"
    except ImportError:
        pass
    return text
