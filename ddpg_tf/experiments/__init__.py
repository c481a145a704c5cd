"""Running many trainings: settings as data, seeds side by side, sweeps, and the command line.

``presets``: named settings (the tutorial's, the paper's, the zoo's). ``runner``: one
process per core. ``threads``: TensorFlow's thread count, which on some CPUs changes the
digits. ``sweep`` and ``tune``: grids of settings over seeds (``tune`` on Ray). ``cli``:
``python -m ddpg_tf train | test | sweep``.
"""
