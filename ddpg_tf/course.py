"""Helpers the course notebooks share: the quick mode used by the tests."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")


def is_quick() -> bool:
    """True when ``DDPG_QUICK=1``: the tests run every notebook with tiny budgets."""
    return os.environ.get("DDPG_QUICK", "") == "1"


def budget(full: T, quick: T) -> T:
    """``full`` for a real run, ``quick`` under ``DDPG_QUICK=1`` (e.g. ``budget(200, 3)`` episodes)."""
    return quick if is_quick() else full


def run_dir() -> Path:
    """Where notebooks leave artifacts for later notebooks; quick and full runs never mix."""
    return Path("runs") / ("quick" if is_quick() else "full")
