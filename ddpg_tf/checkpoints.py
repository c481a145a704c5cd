"""Checkpoints for resumable training, written so that a crash never leaves a half-written one.

A checkpoint is a folder ``latest/`` holding the saved agent (networks, optimizer
moments, replay buffer, RNG states) and ``progress.json`` (the finished episodes'
rewards). It is first written under a temporary name and then renamed into place;
renaming is atomic on one file system, so a killed process leaves either the old
checkpoint or the new one, never a mixture.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path
from typing import Any

from ddpg_tf.agent import DDPGAgent

FORMAT = "ddpg_tf-checkpoint"


def save_checkpoint(agent: DDPGAgent, folder: str | os.PathLike, progress: dict[str, Any]) -> Path:
    """Write ``agent`` and ``progress`` as ``folder/latest``, replacing the previous checkpoint."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    temporary, previous = folder / f".tmp-{os.getpid()}", folder / f".old-{os.getpid()}"
    shutil.rmtree(temporary, ignore_errors=True)
    agent.save(temporary / "agent")
    (temporary / "progress.json").write_text(json.dumps({"format": FORMAT, **progress}))
    latest = folder / "latest"
    if latest.exists():
        os.replace(latest, previous)
    os.replace(temporary, latest)
    shutil.rmtree(previous, ignore_errors=True)
    return latest


def load_checkpoint(agent: DDPGAgent, folder: str | os.PathLike) -> dict[str, Any] | None:
    """Restore ``agent`` from ``folder``'s checkpoint and return its progress, or None if there is none."""
    folder = Path(folder)
    latest = folder / "latest"
    if not latest.exists():
        # Killed between the two renames of save_checkpoint: the previous one is complete.
        previous = sorted(folder.glob(".old-*"))
        if not previous:
            return None
        latest = previous[-1]
    try:
        progress = json.loads((latest / "progress.json").read_text())
    except (OSError, json.JSONDecodeError) as error:
        raise ValueError(f"the checkpoint in {latest} is damaged or partial: {error}") from None
    if progress.get("format") != FORMAT or not isinstance(progress.get("rewards"), list):
        raise ValueError(f"{latest / 'progress.json'} is not a {FORMAT} file")
    try:
        agent.restore(latest / "agent")
    except ValueError as error:
        raise ValueError(f"the checkpoint in {latest} cannot be restored: {error}") from None
    return progress
