"""tools/kernel_start.py: nbval's kernels start one at a time, and a kernel that dies starting says why."""

import threading
import time

import pytest

from tools import kernel_start


def test_nbval_starts_its_kernels_through_the_lock():
    from nbval import plugin

    assert plugin.RunningKernel.__name__ == "SerialStartKernel"


def test_starts_wait_for_each_other(tmp_path):
    lock, events = tmp_path / "start.lock", []

    def start(name):
        with kernel_start.one_start_at_a_time(lock):
            events.append(("in", name))
            time.sleep(0.2)
            events.append(("out", name))

    threads = [threading.Thread(target=start, args=(name,)) for name in "ab"]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert [kind for kind, _ in events] == ["in", "out", "in", "out"]
    assert events[0][1] == events[1][1]


def test_a_kernel_that_dies_once_is_started_again_with_its_stderr_quoted(tmp_path):
    calls = []

    def start(stderr, **kwargs):
        calls.append(kwargs)
        if len(calls) == 1:
            stderr.write(b"zmq.error.ZMQError: Address already in use\n")
            raise RuntimeError("Kernel died before replying to kernel_info")
        stderr.write(b"started\n")
        return "manager", "client"

    with pytest.warns(RuntimeWarning, match="Address already in use"):
        started, stderr = kernel_start.start_kernel(start, lock_path=tmp_path / "l", kernel_name="python3")
    assert started == ("manager", "client")
    assert calls == [{"kernel_name": "python3"}] * 2
    stderr.seek(0)
    assert stderr.read() == b"started\n"  # the second kernel's stderr, not the first's


def test_a_kernel_that_dies_every_time_fails_with_its_stderr(tmp_path):
    def start(stderr, **kwargs):
        stderr.write(b"ImportError: no module named ipykernel\n")
        raise RuntimeError("Kernel died before replying to kernel_info")

    with pytest.warns(RuntimeWarning), pytest.raises(kernel_start.KernelStartError, match="no module named ipykernel"):
        kernel_start.start_kernel(start, lock_path=tmp_path / "l")


def test_other_errors_are_not_retried(tmp_path):
    calls = []

    def start(stderr, **kwargs):
        calls.append(1)
        raise ValueError("not a start-up failure")

    with pytest.raises(ValueError):
        kernel_start.start_kernel(start, lock_path=tmp_path / "l")
    assert calls == [1]
