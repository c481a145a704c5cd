"""What the course itself needs, apart from the algorithm: a learner may skip this folder.

``notebooks``: the quick mode (``DDPG_QUICK=1``) and the helpers the notebooks share,
re-exported here (``from ddpg_tf.course import budget``). ``exercise``: the exercises'
check cells. ``exercise_agents``: the small agents and environments those checks build.
"""

from ddpg_tf.course.notebooks import budget, is_quick, load_or_run, load_or_train_pendulum_agent, on_step_grid, run_dir

__all__ = ["budget", "is_quick", "load_or_run", "load_or_train_pendulum_agent", "on_step_grid", "run_dir"]
