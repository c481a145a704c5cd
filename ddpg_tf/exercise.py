"""Check cells for the exercise notebooks: a clear verdict per task, never a traceback.

An exercise notebook must run from top to bottom even when nothing is done yet,
so a check reports an unfinished task (``NotImplementedError``) or a wrong answer
(``AssertionError``) as one line and carries on; any other error is a bug in the
learner's code and is reported with its type and message.
"""

from __future__ import annotations

from collections.abc import Callable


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
