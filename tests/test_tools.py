"""Small helpers of tools/: what they write into the committed notebooks."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
from execute_notebooks import settle_carriage_returns  # noqa: E402


def test_a_progress_bars_redraws_are_saved_as_its_last_state():
    redraws = "Episode 0, Avg Reward: -1200.00\n\r  0%|  | 0/3\r 33%|# | 1/3\r100%|##| 3/3, avg10=-900\nTest\n"
    assert settle_carriage_returns(redraws) == "Episode 0, Avg Reward: -1200.00\n100%|##| 3/3, avg10=-900\nTest\n"
    assert settle_carriage_returns("no bar\n") == "no bar\n"
