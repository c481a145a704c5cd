"""The suite's time against its budget, printed at the end of ``make test``: no test fails on time.

Timings move with the machine and its load, so a timed test would fail on a slow day and block
work. Instead every run ends with the total against ``SUITE_SECONDS`` and the tests that took
longer than ``TEST_SECONDS`` (setup, call and teardown together, as ``--durations`` counts
them), so that a slow test or a slower suite shows where everyone looks. The budget is the one
``make test`` is held to on the 2-core machine (README), less the installing before pytest starts.
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Iterable
from typing import Any

# pytest's share of make test's 10 minutes on the 2-core machine: installing from nothing (requirements.txt and the
# two extras, uv) took about 26 s of the fresh clone's make test (README), which pytest does not see.
SUITE_SECONDS = 570.0
TEST_SECONDS = 20.0
FILES_LISTED = 12


def test_seconds(reports: Iterable[Any]) -> dict[str, float]:
    """Seconds per test id, its setup, call and teardown summed (one report per phase)."""
    seconds: dict[str, float] = defaultdict(float)
    for report in reports:
        seconds[report.nodeid] += float(getattr(report, "duration", 0.0))
    return dict(seconds)


def summary(wall_seconds: float, seconds: dict[str, float], workers: int) -> list[str]:
    """The lines of the report: the total against the budget, then each test over its budget, slowest first."""
    over = sorted(((s, nodeid) for nodeid, s in seconds.items() if s > TEST_SECONDS), reverse=True)
    verdict = "within" if wall_seconds <= SUITE_SECONDS else f"over by {wall_seconds - SUITE_SECONDS:.0f} s"
    lines = [f"time budget: {wall_seconds:.0f} s in pytest of {SUITE_SECONDS:.0f} s, make test's 10 minutes less "
             f"installing ({verdict}); "
             f"{sum(seconds.values()):.0f} s of test time on {workers} worker(s); "
             f"{len(over)} of {len(seconds)} tests over {TEST_SECONDS:.0f} s"]  # fmt: skip
    lines += [f"  {s:6.1f} s  {nodeid}" for s, nodeid in over]
    files = by_file(seconds)
    lines.append(f"test time by file, the {min(FILES_LISTED, len(files))} largest of {len(files)}:")
    lines += [f"  {s:6.1f} s  {count:4d} tests  {path}" for path, (s, count) in list(files.items())[:FILES_LISTED]]
    return lines


def by_file(seconds: dict[str, float]) -> dict[str, tuple[float, int]]:
    """Test time and number of tests per file (a notebook's cells are its tests), largest first."""
    totals: dict[str, list] = defaultdict(lambda: [0.0, 0])
    for nodeid, s in seconds.items():
        total = totals[nodeid.split("::")[0]]
        total[0] += s
        total[1] += 1
    return {path: (s, count) for path, (s, count) in sorted(totals.items(), key=lambda item: -item[1][0])}


class TimeBudget:
    """The pytest plugin: remembers when the session started, prints the summary at its end."""

    def __init__(self) -> None:
        self.start = time.monotonic()

    def pytest_terminal_summary(self, terminalreporter: Any, exitstatus: int, config: Any) -> None:
        reports = [report for key in ("passed", "failed", "error", "skipped", "xfailed", "xpassed")
                   for report in terminalreporter.stats.get(key, []) if hasattr(report, "nodeid")]  # fmt: skip
        workers = getattr(config.option, "numprocesses", None) or 1
        terminalreporter.section("time budget")
        for line in summary(time.monotonic() - self.start, test_seconds(reports), workers):
            terminalreporter.write_line(line)
