"""DDPG's variants, each a subclass that holds only its own changes to ``ddpg_tf.agent.DDPGAgent``.

``td3``: TD3's three changes (Fujimoto et al. 2018). ``prioritized_replay``: replay in
proportion to the TD error (Schaul et al. 2016). ``factory``: which class a set of
hyperparameters needs (``make_agent``), for code that takes settings as data. Read
``ddpg_tf/agent.py`` first: these only make sense beside it.
"""
