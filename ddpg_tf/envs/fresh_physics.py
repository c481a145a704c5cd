"""A wrapper that gives a Box2D task a new physics world at every reset, so that a resumed run can be exact.

Box2D's tasks (LunarLander, BipedalWalker) create one ``Box2D.b2World`` when they are made
and, at each reset, destroy their bodies and build new ones in that same world. The
world keeps an internal order (its broad phase, its contact lists) from every earlier
episode, which steers the solver's floating-point sums: a fresh environment given the
same random generators and the same actions drifts from a long-lived one within a few
dozen steps. A checkpoint can save the generators but not that world, so a run resumed
on a Box2D task parts from the uninterrupted run after a few episodes.

``FreshPhysicsOnReset`` removes the history instead of saving it: before each reset it
destroys the bodies and replaces the world with a new one, so an episode's physics
depends only on the generators and the actions. It is an option, off in every preset:
switching it on changes the digits of every Box2D run, including the committed ones.
"""

from __future__ import annotations

from typing import Any

import gymnasium


class FreshPhysicsOnReset(gymnasium.Wrapper):
    """Build a new ``b2World`` before each reset of a Box2D environment (see the module's docstring)."""

    def __init__(self, env: gymnasium.Env) -> None:
        world = getattr(env.unwrapped, "world", None)
        if world is None or not hasattr(env.unwrapped, "_destroy"):
            raise ValueError(f"{env.unwrapped.__class__.__name__} has no Box2D world to rebuild: "
                             "FreshPhysicsOnReset is for gymnasium's Box2D tasks")  # fmt: skip
        super().__init__(env)
        self._world_class = type(world)

    def reset(self, **kwargs: Any) -> tuple[Any, dict[str, Any]]:
        inner = self.env.unwrapped
        inner._destroy()  # the bodies belong to the old world: remove them while it exists
        inner.world = self._world_class()
        return self.env.reset(**kwargs)
