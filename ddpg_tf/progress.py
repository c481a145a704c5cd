"""A progress bar for long training runs, beside the tutorial's 10-episode lines.

tqdm rather than ``keras.utils.Progbar``: Progbar decides it may redraw in place
whenever the ``posix`` module is loaded, that is always on Linux, so it writes
carriage returns and ANSI codes into log files too. Here the bar goes to stderr, and
only where something redraws it: a terminal or a Jupyter front end.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

import numpy as np


def progress_bar_wanted() -> bool:
    """True on a terminal or in a Jupyter kernel: where something redraws the bar in place."""
    in_kernel = "ipykernel" in sys.modules
    return in_kernel or (hasattr(sys.stderr, "isatty") and sys.stderr.isatty())


class ProgressBar:
    """Episodes done out of the run's total, with the running average return and steps."""

    def __init__(self, num_episodes: int, done: int = 0, window: int = 10) -> None:
        from tqdm.std import tqdm  # the plain text bar; tqdm.auto would want ipywidgets

        self.window = window
        # Redrawn at most every 2 s, so a notebook's saved stderr stays small.
        self._bar = tqdm(total=num_episodes, initial=done, unit="episode", file=sys.stderr,
                         mininterval=2.0, dynamic_ncols=True, leave=True)  # fmt: skip

    def update(self, rewards: Sequence[float], total_steps: int) -> None:
        average = float(np.mean(rewards[-self.window :]))
        self._bar.set_postfix_str(f"avg{self.window}={average:.1f}, steps={total_steps}", refresh=False)
        self._bar.update(1)

    def close(self) -> None:
        """Finish the bar, and flush: tqdm ends it with a newline it leaves unflushed.

        In a Jupyter kernel stderr is sent on its own schedule, so that newline would
        arrive after the next ``print`` and show as an empty stderr block below it.
        """
        self._bar.close()
        sys.stderr.flush()
