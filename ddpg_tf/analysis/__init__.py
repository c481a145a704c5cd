"""Measuring an agent, never changing it: tests on held-out starts, bias probes, diagnostics.

``evaluation``: train, then test on start states the run never saw (``train_and_test``).
``bias``: how far the critic's estimate lies from the returns it predicts. ``diagnostics``:
losses and the mean Q during training. ``recording``: an episode as a GIF.
``comparison``: rliable's interquartile mean, intervals and probability of improvement.
"""
