"""nbval's notebook kernels, started one at a time across pytest-xdist workers, their start-up failures readable.

Under ``make test`` (``pytest -n 2``) both workers start a notebook kernel at the same moment.
jupyter_client chooses a kernel's five TCP ports by binding and releasing them, and the kernel
binds them again a moment later, so two kernels started together can race for a port; a kernel
that loses dies before it answers. A fresh-clone CI run once lost every cell of one notebook
to "Kernel died before replying to kernel_info", and nothing said why (such a race is one
candidate), because nbval sends the kernel's stderr to /dev/null. Here each start holds a lock
file (outside the repository) until the kernel has answered, the kernel's stderr goes to a
temporary file, and a kernel that dies while starting is started once more, with a warning
that quotes what it wrote.
A second death fails the notebook with that text.
"""

from __future__ import annotations

import fcntl
import os
import tempfile
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

LOCK_PATH = Path(tempfile.gettempdir()) / f"ddpg-tf-kernel-start-{os.getuid()}.lock"


class KernelStartError(RuntimeError):
    """A notebook kernel died (or stayed silent) while starting, on every attempt."""


@contextmanager
def one_start_at_a_time(path: Path = LOCK_PATH) -> Iterator[None]:
    """Hold an exclusive lock on ``path``: other processes (and threads) that ask for it wait."""
    with open(path, "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def _tail(stderr: IO[bytes], limit: int = 3000) -> str:
    stderr.flush()
    stderr.seek(0)
    text = stderr.read().decode(errors="replace").strip()
    return text[-limit:] if text else "(the kernel wrote nothing to stderr)"


def _start_once(start: Callable[..., Any], lock_path: Path, kwargs: dict[str, Any]) -> tuple[Any, IO[bytes]]:
    stderr = tempfile.TemporaryFile()
    try:
        with one_start_at_a_time(lock_path):
            return start(stderr=stderr, **kwargs), stderr
    except RuntimeError as error:
        message = f"{error}; the kernel's stderr:\n{_tail(stderr)}"
        stderr.close()
        raise KernelStartError(message) from error


def start_kernel(start: Callable[..., Any], *, attempts: int = 2, lock_path: Path = LOCK_PATH,
                 **kwargs: Any) -> tuple[Any, IO[bytes]]:
    """``start(stderr=<temporary file>, **kwargs)`` under the lock; again if it raises RuntimeError.

    Returns what ``start`` returned and the open file that receives the kernel's stderr.
    """
    if attempts < 1:
        raise ValueError(f"attempts must be at least 1, got {attempts!r}")
    for attempt in range(1, attempts):
        try:
            return _start_once(start, lock_path, kwargs)
        except KernelStartError as error:
            warnings.warn(f"kernel start {attempt} of {attempts} failed, starting it again: {error}",
                          RuntimeWarning, stacklevel=2)
    return _start_once(start, lock_path, kwargs)


def install() -> None:
    """Make nbval start its kernels through ``start_kernel`` (call once, from conftest.py)."""
    from nbval import kernel, plugin

    class SerialStartKernel(kernel.RunningKernel):
        def __init__(self, kernel_name: str, cwd: str | None = None, startup_timeout: int = 60) -> None:
            (self.km, self.kc), self.stderr = start_kernel(
                kernel.start_new_kernel, startup_timeout=startup_timeout, kernel_name=kernel_name, cwd=cwd)
            self._ensure_iopub_up()

    plugin.RunningKernel = SerialStartKernel
