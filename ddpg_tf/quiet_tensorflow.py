"""Import TensorFlow without its start-up page of C++ log lines.

Importing TensorFlow prints, straight to file descriptor 2 and before any Python
setting can stop it, absl's ``WARNING: All log messages before absl::InitializeLog()``
banner and INFO lines about oneDNN and CPU instructions; the first XLA compilation
adds more (``XLA service ... initialized``, ``Compiled cluster using XLA!``). None of
them is a problem, but Jupyter shows them as error-coloured blocks and learners take
them for errors. Two things silence them for good (measured on TF 2.21):

* ``TF_CPP_MIN_LOG_LEVEL=1`` before TensorFlow loads drops C++ INFO lines (the XLA
  ones included) while keeping its warnings and errors;
* pointing descriptor 2 at ``/dev/null`` during ``import tensorflow`` drops the
  banner that absl writes before it reads that setting.

Python exceptions still propagate (descriptor 2 is restored before they surface).
Importing ``ddpg_tf`` runs this first. Set ``DDPG_TF_STARTUP_LOG=1`` (or your own
``TF_CPP_MIN_LOG_LEVEL``) before importing ``ddpg_tf`` to see TensorFlow's start-up
lines again.
"""

from __future__ import annotations

import os
import sys


def import_tensorflow_quietly() -> None:
    """Load TensorFlow once with its start-up chatter hidden; a no-op if it is loaded already."""
    if "tensorflow" in sys.modules or os.environ.get("DDPG_TF_STARTUP_LOG") == "1":
        return
    os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "1")
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError, AttributeError):  # no descriptor 2 to borrow (an embedded interpreter)
        import tensorflow  # noqa: F401
        return
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 2)
    try:
        import tensorflow  # noqa: F401
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(null)


import_tensorflow_quietly()
