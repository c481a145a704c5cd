"""Check cells for the exercise notebooks: a clear verdict per task, never a traceback.

An exercise notebook must run from top to bottom even when nothing is done yet,
so a check reports an unfinished task (``NotImplementedError``) or a wrong answer
(``AssertionError``) as one line and carries on; any other error is a bug in the
learner's code and is reported with its type and message.
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ddpg_tf.agent import DDPGAgent


def check(task: str, test: Callable[[], object]) -> bool:
    """Run ``test`` (which asserts what a correct answer satisfies) and print the verdict."""
    try:
        test()
    except NotImplementedError:
        print(f"[not done yet] {task}: replace the `raise NotImplementedError` with your code")
        return False
    except AssertionError as error:
        print(f"[not right yet] {task}: {error}")
        return False
    except Exception as error:  # noqa: BLE001 - report any bug in the learner's code, don't crash
        print(f"[error] {task}: {type(error).__name__}: {error}")
        return False
    print(f"[correct] {task}")
    return True


def is_done(function: Callable[..., object], *args: object, **kwargs: object) -> bool:
    """True once calling ``function`` no longer raises ``NotImplementedError`` (for optional cells)."""
    try:
        function(*args, **kwargs)
    except NotImplementedError:
        return False
    return True


@contextlib.contextmanager
def agents_made() -> Iterator[list[DDPGAgent]]:
    """Collect every ``DDPGAgent`` built inside the block.

    A check can then look at how the learner's code built its agent (the
    hyperparameters it got, the transitions it stored), which the return value
    alone may not reveal: a forgotten ``**hyperparameters`` still returns a
    plausible score. The class is patched for the block only, so the learner's
    code is found however it refers to the class.
    """
    from ddpg_tf.agent import DDPGAgent

    made: list[DDPGAgent] = []
    original = DDPGAgent.__init__

    @functools.wraps(original)
    def recording_init(self: DDPGAgent, *args: object, **kwargs: object) -> None:
        original(self, *args, **kwargs)
        made.append(self)

    DDPGAgent.__init__ = recording_init  # type: ignore[method-assign]
    try:
        yield made
    finally:
        DDPGAgent.__init__ = original  # type: ignore[method-assign]
