"""Repository-wide pytest settings: notebooks run in quick mode and compare only what is stable."""

import atexit
import os
import sys

# nbval's kernels inherit this process's environment: every notebook runs its
# tiny DDPG_QUICK budget under the tests unless DDPG_QUICK is set otherwise.
os.environ.setdefault("DDPG_QUICK", "1")
os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")
# Compiling an agent's XLA programs takes seconds, a test's short run milliseconds: the suite's agents
# (notebooks' kernels and worker processes too) default to jit_compile=False; the tests marked
# ``xla`` (tests/conftest.py) and every agent given jit_compile=True still compile.
os.environ.setdefault("DDPG_TF_JIT_COMPILE", "0")
os.environ.setdefault("MPLBACKEND", "module://matplotlib_inline.backend_inline")
# One TensorFlow thread per process: ``make test`` runs two workers on two cores, and a second intra-op or
# inter-op thread per worker only competes with the other worker (idle pool threads spin before they sleep),
# which measurably cost CPU time here. tests/test_threads.py sets its own counts in its child processes.
os.environ.setdefault("TF_NUM_INTRAOP_THREADS", "1")
os.environ.setdefault("TF_NUM_INTEROP_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
# Ray starts its workers at nice 15; under ``make test`` the other xdist worker keeps a core busy
# at nice 0, so a Ray worker got a sliver of a core and took minutes to import TensorFlow
# (tests/test_tune.py: the runner's Ray backend and Tune). At nice 0 they share the cores fairly.
os.environ.setdefault("RAY_worker_niceness", "0")
# Tune's default CSV, JSON and TensorBoard loggers write per-trial files that the sweep's records do not come from
# (about 7 s of tests/test_tune.py here, set in the process before Ray starts); Tune's experiment records remain.
os.environ.setdefault("TUNE_DISABLE_AUTO_CALLBACK_LOGGERS", "1")


def pytest_configure(config):
    """nbval's kernels start one at a time across the workers, their start-up failures readable;
    the run ends with its time against the suite's budget (``tools/time_budget.py``), once, in the controller;
    an xdist worker exits without the interpreter's teardown (``exit_without_teardown``)."""
    from tools.kernel_start import install
    from tools.time_budget import TimeBudget

    install()
    if not hasattr(config, "workerinput"):  # not in an xdist worker
        config.pluginmanager.register(TimeBudget(), "time-budget")
    else:
        atexit.register(exit_without_teardown)


def exit_without_teardown() -> None:
    """An xdist worker's last step, after it has sent its results and the exit handlers registered since it
    started (TensorFlow's, Ray's) have run: leave without the interpreter's teardown. A worker that has run
    hundreds of agents under TensorFlow took seconds to free them all, and the controller waits for both
    workers before it prints the summary."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)


def pytest_collectstart(collector):
    """TensorFlow's log lines (stderr) and rich HTML differ run to run: compare text only."""
    if getattr(collector, "path", None) is not None and collector.path.suffix == ".ipynb":
        collector.skip_compare += ("text/html", "application/javascript", "stderr")


def pytest_collection_modifyitems(config, items):
    """Under ``pytest -n 2`` (``make test``) a notebook's cells must stay together, in order, on one worker.

    Each notebook is a group of its own (an exercise or a solution too, when named on the command
    line: ``make test`` runs those in the test process), so the two workers share the notebooks
    out; notebooks 05, 06 and 08 are one group, in that order, because 06 and 08 load the agent
    that 05 saves (``ddpg_tf.course.run_dir``). Plain tests are spread one by one. Without
    ``--dist loadgroup`` the marks do nothing.
    """
    import pytest

    for item in items:
        path = getattr(item, "path", None)
        if path is not None and path.suffix == ".ipynb":
            item.add_marker(pytest.mark.xdist_group(notebook_group(path)))


PENDULUM_AGENT_NOTEBOOKS = ("05_", "06_", "08_")  # 05 trains and saves the agent that 06 and 08 load


def notebook_group(path) -> str:
    """The xdist group of a notebook's cells: its own, but one for the notebooks that share notebook 05's agent."""
    if path.parent.name == "notebooks" and path.name.startswith(PENDULUM_AGENT_NOTEBOOKS):
        return "notebooks/pendulum-agent"
    return f"{path.parent.name}/{path.name}"
