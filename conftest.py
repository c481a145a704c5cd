"""Repository-wide pytest settings: notebooks run in quick mode and compare only what is stable."""

import os

# nbval's kernels inherit this process's environment: every notebook runs its
# tiny DDPG_QUICK budget under the tests unless DDPG_QUICK is set otherwise.
os.environ.setdefault("DDPG_QUICK", "1")
os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")
os.environ.setdefault("MPLBACKEND", "module://matplotlib_inline.backend_inline")


def pytest_collectstart(collector):
    """TensorFlow's log lines (stderr) and rich HTML differ run to run: compare text only."""
    if getattr(collector, "path", None) is not None and collector.path.suffix == ".ipynb":
        collector.skip_compare += ("text/html", "application/javascript", "stderr")
