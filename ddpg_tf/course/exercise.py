"""Check cells for the exercise notebooks: a clear verdict per task, never a traceback.

An exercise notebook must run from top to bottom even when nothing is done yet,
so a check reports an unfinished task (``NotImplementedError``) or a wrong answer
(``AssertionError``) as one line and carries on; any other error is a bug in the
learner's code and is reported in one sentence: what kind of mistake the error
usually means, the error's own words, and the line of the learner's code it came from.

What a check needs beyond that lives here too: ``agents_made`` and ``runs_recorded``
watch what the learner's code built and ran (the agent's settings, every episode's
reset seed and actions), and ``name_the_mistake`` compares an answer with the
answers the likely mistakes would give, so that a hint can say which one was made.
The agents the checks themselves need are made in ``ddpg_tf.course.exercise_agents``.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import linecache
import re
import sysconfig
import traceback
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ddpg_tf.agent import DDPGAgent

ANSI_ESCAPE = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")
LONGEST_MESSAGE = 400  # characters of an error's own message that a verdict quotes


def check(task: str, test: Callable[[], object]) -> bool:
    """Run ``test`` (which asserts what a correct answer satisfies) and print the verdict."""
    try:
        test()
    except NotImplementedError:
        print(f"[not done yet] {task}: replace the `raise NotImplementedError` with your code")
        return False
    except AssertionError as error:
        print(f"[not right yet] {task}: {one_line(str(error))}")
        return False
    except Exception as error:  # noqa: BLE001 - report any bug in the learner's code, don't crash
        print(f"[error] {task}: {explain(error)}")
        return False
    print(f"[correct] {task}")
    return True


def one_line(text: str, limit: int | None = None) -> str:
    """``text`` without terminal colour codes, its lines and runs of spaces joined by one space."""
    text = " ".join(ANSI_ESCAPE.sub("", text).split())
    return text if limit is None or len(text) <= limit else text[: limit - 3].rstrip() + "..."


# The errors a learner's code commonly raises, each with what it usually means (a sentence that
# ends where the error's own words follow). Matched in order against "TypeName: message".
EXPLANATIONS: list[tuple[re.Pattern[str], str]] = [
    (re.compile(r"truth value of an array with more than one element is ambiguous"),
     "an `if`, `and`/`or`, or Python's `min()`/`max()` was given an array of many values, which has no single "
     "truth value: choose elementwise with np.minimum, np.maximum or np.where (tf.minimum, tf.maximum, tf.where)"),
    (re.compile(r"truth value of an empty array"), "an `if` was given an empty array"),
    (re.compile(r"could not be broadcast together|Incompatible shapes|incompatible with the layer|Ranks of all input|"
                r"expected axis -?\d+ of input shape|Dimensions must be equal|shapes .* not aligned|"
                r"cannot reshape|must have the same shape|size of tensor|Matrix size-incompatible"),
     "a shape error: two arrays whose shapes do not fit were combined, or a network got an input of the wrong "
     "shape; print the shapes of what that line combines (arr.shape) and compare them with the task's"),
    (re.compile(r"'numpy\.ndarray' object has no attribute 'numpy'"),
     "a numpy array has no .numpy(): only TensorFlow tensors have it, and this value is numpy already "
     "(np.minimum, np.clip and other numpy functions return numpy arrays)"),
    (re.compile(r"'(tensorflow\.python\.framework\.ops\.)?EagerTensor' object has no attribute"),
     "a TensorFlow tensor lacks that numpy method: convert it first, tensor.numpy() or np.asarray(tensor)"),
    (re.compile(r"unknown hyperparameter"), "an argument name the agent does not know (a typo?)"),
]


def explain(error: BaseException) -> str:
    """One line for an unexpected error: what it usually means, its own words, where in the learner's code."""
    words = one_line(f"{type(error).__name__}: {_own_words(error)}", LONGEST_MESSAGE)
    meaning = next((text for pattern, text in EXPLANATIONS if pattern.search(words)), None)
    where = learner_line(error)
    return "; ".join(part for part in (meaning, f"the error was {words}" if meaning else words, where) if part)


def _own_words(error: BaseException) -> str:
    """The error's message without what TensorFlow and Keras wrap around it."""
    message = getattr(error, "message", None)
    text = message if isinstance(message, str) and message else str(error)
    text = text.split("Arguments received by", 1)[0]  # Keras: the call's arguments, often dozens of lines
    return re.sub(r"\{\{function_node [^}]*\}\}\s*|\s*\[Op:\w+\].*$", "", text.strip(), flags=re.DOTALL)


_LIBRARIES = tuple(str(Path(p).resolve()) for p in {sysconfig.get_paths()["stdlib"], sysconfig.get_paths()["purelib"],
                                                    sysconfig.get_paths()["platlib"], Path(__file__).parent})


def learner_line(error: BaseException) -> str | None:
    """Where the error came from in the notebook's own code: the innermost frame outside every library."""
    frames = [frame for frame in traceback.extract_tb(error.__traceback__) if not _in_library(frame.filename)]
    if not frames:
        return None
    frame = frames[-1]
    code = (frame.line or linecache.getline(frame.filename, frame.lineno)).strip()
    return f"in {frame.name}" + (f", at `{one_line(code, 160)}`" if code else "")


def _in_library(filename: str) -> bool:
    """A frame of Python, an installed package or ddpg_tf; a notebook cell's file (or ``<cell>``) is none of them."""
    if filename.startswith("<"):  # "<cell>" is an exec'd cell; "<string>" code that dataclasses and the like write
        return filename.startswith(("<frozen", "<string>"))
    try:
        path = str(Path(filename).resolve())
    except OSError:
        return False
    return path.startswith(_LIBRARIES) or "site-packages" in path or "dist-packages" in path


_SHAPE = re.compile(r"[\(\[](\d+(?:,\s*\d+)+)[\)\]]")


def shapes_in(error: BaseException) -> set[tuple[int, ...]]:
    """The array shapes an error's message names, e.g. ``{(256, 3), (256, 2)}`` for numpy's and TF's shape errors."""
    return {tuple(int(n) for n in match.split(",")) for match in _SHAPE.findall(str(error))}


def is_done(function: Callable[..., object], *args: object, **kwargs: object) -> bool:
    """True once calling ``function`` no longer raises ``NotImplementedError`` (for optional cells)."""
    try:
        function(*args, **kwargs)
    except NotImplementedError:
        return False
    return True


def needs_numpy(value: object, what: str, why: str = "") -> np.ndarray:
    """``value`` if it is a numpy array, else an ``AssertionError`` that says what it is and how to convert it."""
    if not isinstance(value, np.ndarray):
        kind = type(value).__name__
        hint = "call .numpy() on it (or np.asarray(...))" if hasattr(value, "numpy") else "np.asarray(...) makes one"
        raise AssertionError(f"{what} should be a numpy array, got {kind}: {hint}" + (f"; {why}" if why else ""))
    return value


def name_the_mistake(mine: Any, variants: Mapping[str, Any], atol: float = 1e-5) -> str | None:
    """The first of ``variants`` (hint -> what that mistake gives) that ``mine`` matches, if any.

    A check computes the answers the likely mistakes give on its own data and raises
    the hint of the one that the learner's answer equals: "your target matches the one
    computed with the online actor" says more than "your target is wrong".
    """
    mine = np.asarray(mine, dtype=np.float64)
    for hint, wrong in variants.items():
        wrong = np.asarray(wrong, dtype=np.float64)
        if wrong.shape == mine.shape and np.allclose(mine, wrong, atol=atol, rtol=0):
            return hint
    return None


@contextlib.contextmanager
def agents_made() -> Iterator[list[DDPGAgent]]:
    """Collect every ``DDPGAgent`` built inside the block.

    A check can then look at how the learner's code built its agent (the
    hyperparameters it got, the transitions it stored), which the return value
    alone may not reveal: a forgotten ``**hyperparameters`` still returns a
    plausible score. The class is patched for the block only, so the learner's
    code is found however it refers to the class. While the block runs, each
    agent also notes the ``update_every`` that ``train`` gave it (``update_every_used``).
    """
    from ddpg_tf.agent import DDPGAgent

    made: list[DDPGAgent] = []
    original = DDPGAgent.__init__

    @functools.wraps(original)
    def recording_init(self: DDPGAgent, *args: object, **kwargs: object) -> None:
        original(self, *args, **kwargs)
        made.append(self)
        used: list[int | str] = []
        start_training = self.start_training  # train calls it once, with its update_every

        def recording_start(update_every: int | str) -> None:
            used.append(update_every)
            start_training(update_every)

        self.__dict__["_update_every_used"] = used
        self.__dict__["start_training"] = recording_start

    DDPGAgent.__init__ = recording_init  # type: ignore[method-assign]
    try:
        yield made
    finally:
        DDPGAgent.__init__ = original  # type: ignore[method-assign]
        for agent in made:  # the class's own start_training again
            agent.__dict__.pop("start_training", None)


def update_every_used(agent: DDPGAgent) -> list[int | str]:
    """The ``update_every`` of each ``train(...)`` call on ``agent`` inside ``agents_made`` (or ``runs_recorded``)."""
    return list(agent.__dict__.get("_update_every_used", []))


def settings_of(agent: DDPGAgent, names: Iterable[str]) -> dict[str, Any]:
    """The agent's values of ``names``, a sequence as a tuple: the ``[32]`` a learner may pass is the ``(32,)``
    a check asks for (the agent keeps ``hidden_units`` as it was given)."""
    values = {name: agent.hyperparameters[name] for name in names}
    return {name: tuple(value) if isinstance(value, (list, tuple)) else value for name, value in values.items()}


@dataclasses.dataclass(eq=False)  # compared by identity: the arrays have no single truth value
class Episode:
    """One episode an environment made in ``runs_recorded`` ran: from its reset to the next one."""

    env_id: str
    seed: int | None
    states: list[np.ndarray]  # the state before each action (and the last one reached)
    actions: list[np.ndarray] = dataclasses.field(default_factory=list)
    rewards: list[float] = dataclasses.field(default_factory=list)
    stored_before: int = 0  # transitions the agents' buffers held at the reset ...
    stored_after: int | None = None  # ... and when the next episode began (or the block ended)
    ended: bool = False  # whether the environment ended it (terminated or truncated) rather than the caller

    @property
    def length(self) -> int:
        return len(self.actions)

    @property
    def total(self) -> float:
        return float(np.sum(self.rewards))

    @property
    def trained(self) -> bool:
        """Whether its transitions went into a replay buffer: training does that, a test does not."""
        return self.stored_after is not None and self.stored_after > self.stored_before


@dataclasses.dataclass
class Recording:
    """What the code inside ``runs_recorded`` built and ran, in order."""

    agents: list[DDPGAgent]
    episodes: list[Episode]

    def training(self) -> list[Episode]:
        return [episode for episode in self.episodes if episode.trained]

    def tests(self) -> list[Episode]:
        """The episodes that stored nothing (a test, an evaluation) and ran at least one step."""
        return [episode for episode in self.episodes if not episode.trained and episode.length]


@contextlib.contextmanager
def runs_recorded() -> Iterator[Recording]:
    """Record the agents built and every episode run in environments made by ``gymnasium.make`` in the block.

    Each environment is wrapped so that its resets (with their seeds), the states it
    returned and the actions it was given are kept; the wrapper changes nothing the
    environment does. A check then sees whether a test ran after training, on which
    seeds, and with which actions, however the learner's code did it.
    """
    import gymnasium

    episodes: list[Episode] = []
    original_make = gymnasium.make

    with agents_made() as agents:

        def stored() -> int:
            return sum(len(agent.buffer) for agent in agents)

        def close_open_episodes() -> None:
            for episode in episodes:
                if episode.stored_after is None:
                    episode.stored_after = stored()

        class Recorder(gymnasium.Wrapper):
            @property
            def spec(self) -> Any:  # the environment's own spec (time limit and all), not a wrapped one
                return self.env.spec

            def reset(self, *, seed: int | None = None, options: dict | None = None) -> Any:
                close_open_episodes()
                state, info = self.env.reset(seed=seed, options=options)
                spec = self.env.spec
                episodes.append(Episode(spec.id if spec else "?", seed, [np.array(state)], stored_before=stored()))
                self.episode = episodes[-1]
                return state, info

            def step(self, action: Any) -> Any:
                state, reward, terminated, truncated, info = self.env.step(action)
                episode = getattr(self, "episode", None)
                if episode is not None:
                    episode.actions.append(np.array(action, dtype=np.float64, copy=True))
                    episode.rewards.append(float(reward))
                    episode.states.append(np.array(state))
                    episode.ended = episode.ended or bool(terminated or truncated)
                return state, reward, terminated, truncated, info

        @functools.wraps(original_make)
        def recording_make(*args: Any, **kwargs: Any) -> Any:
            return Recorder(original_make(*args, **kwargs))

        gymnasium.make = recording_make  # type: ignore[assignment]
        recording = Recording(agents, episodes)
        try:
            yield recording
        finally:
            gymnasium.make = original_make  # type: ignore[assignment]
            close_open_episodes()


def noise_free_gap(agent: DDPGAgent, episode: Episode) -> float:
    """The largest difference between an episode's actions and ``agent``'s noise-free actions at its states."""
    if not episode.actions:
        return 0.0
    from ddpg_tf.fast import policy_snapshot  # get_action in numpy: many states, quickly

    act = policy_snapshot(agent, add_noise=False)
    expected = np.array([act(state) for state in episode.states[: episode.length]], dtype=np.float64)
    return float(np.max(np.abs(np.array(episode.actions) - expected)))


def check_tested(recording: Recording, agent: DDPGAgent, answer: float, *, episodes: int, first_seed: int,
                 call: str, name: str = "your return", max_steps: int | None = None) -> None:  # fmt: skip
    """Assert that ``answer`` is the mean of ``episodes`` noise-free test episodes of the trained ``agent``.

    The test must run after the training, from the seeds ``first_seed``, ``first_seed + 1``, ...
    (which the training did not use), with the agent's noise-free actions, each episode to its
    end (the environment's, or ``max_steps`` steps). Each way of getting that wrong is named,
    with ``call`` (how the task's text says to test) as the fix. The answer is compared with
    the mean and with what a sum, a median, a maximum ... of the test returns would give,
    which differ when the episodes do (so give a check at least three test episodes).
    """
    training, tests = recording.training(), recording.tests()
    # the means of the last k training returns, k = 1 ... all: what an answer without a test returns
    from_training = [np.mean([e.total for e in training[-k:]]) for k in range(1, len(training) + 1)]
    if not tests:
        if any(np.isclose(answer, value, atol=1e-3) for value in from_training):
            raise AssertionError(
                f"{name} is a mean of training returns (with exploration noise, from the training's start "
                f"states): no episode ran after the training. Test the trained agent: {call}"
            )
        raise AssertionError(f"no test episode ran after the training (none that stored nothing): {call}")
    if training and recording.episodes.index(tests[0]) < recording.episodes.index(training[-1]):
        raise AssertionError(f"a test episode ran before the training ended: test the trained agent, after train(...): "
                             f"{call}")  # fmt: skip
    if len(tests) != episodes:
        raise AssertionError(f"{len(tests)} test episode(s) ran after the training, the task asks for {episodes}: "
                             f"{call}")  # fmt: skip
    seeds = [episode.seed for episode in tests]
    wanted = [first_seed + i for i in range(episodes)]
    if seeds != wanted:
        used = {episode.seed for episode in training} - {None}
        if None in seeds:
            why = "some test episodes were not seeded, so the score changes from call to call"
        elif used & set(seeds):
            why = f"seed {sorted(used & set(seeds))[0]} is one the training used: the test would replay training states"
        elif training and training[0].seed is not None and seeds == [s - training[0].seed for s in wanted]:
            why = f"the training's seed ({training[0].seed}) is not added: start from {seeds[0]} + seed"
        else:
            why = "other seeds than the task's"
        raise AssertionError(f"the test episodes started from the seeds {seeds}, expected {wanted} ({why}): {call}")
    gap = max(noise_free_gap(agent, episode) for episode in tests)
    if gap > 1e-4:
        raise AssertionError(
            f"the test episodes' actions differ from the trained agent's noise-free actions by up to {gap:.3g}: "
            f"a test acts without exploration noise, agent.get_action(state, add_noise=False) (test_agent does): "
            f"{call}"
        )
    cut = [episode.length for episode in tests if not episode.ended and episode.length != max_steps]
    if cut:
        limit = f"max_steps={max_steps} steps" if max_steps is not None else "the environment's time limit"
        raise AssertionError(f"test episodes stopped after {cut[0]} steps, before the environment ended them "
                             f"(terminated, or truncated at {limit}): run each test episode to its end: "
                             f"{call}")  # fmt: skip
    returns = [episode.total for episode in tests]
    test_mean = float(np.mean(returns))
    if not np.isclose(answer, test_mean, atol=1e-3):
        others = {
            "a mean of training returns": from_training,
            f"the sum of the {episodes} test returns, not their mean": [np.sum(returns)],
            "their median (np.median), not their mean": [np.median(returns)],
            "the best test return (the maximum), not the mean": [np.max(returns)],
            "the worst test return (the minimum), not the mean": [np.min(returns)],
            "the first test episode's return alone": returns[:1],
            "the last test episode's return alone": returns[-1:],
        }
        matched = [what for what, values in others.items() if any(np.isclose(answer, v, atol=1e-3) for v in values)]
        raise AssertionError(f"the test episodes ran right, and their returns are {np.round(returns, 1).tolist()} "
                             f"(mean {test_mean:.3f}), but {name} is " + (" or ".join(matched) if matched else
                             f"{answer:.3f}") + f": return the mean of all {episodes} test returns")  # fmt: skip


def training_seeds(recording: Recording) -> Sequence[int | None]:
    """The seed each training episode's reset got (``train`` seeds the first one only)."""
    return [episode.seed for episode in recording.training()]
