"""Environments the course adds to gymnasium's, and a wrapper for exact resumes on Box2D.

``applications``: the data-centre cooling and vehicle-control tasks of notebook 09 (the
tutorial's application examples; importing this package registers them for
``gymnasium.make``). ``fresh_physics``: a new Box2D world at every reset. Nothing in the
agent's own path imports from here.
"""

from ddpg_tf.envs.applications import (
    DATA_CENTRE_ID,
    DATA_CENTRE_STEPS,
    VEHICLE_ID,
    VEHICLE_STEPS,
    DataCentreCoolingEnv,
    VehicleControlEnv,
    register_envs,
    rescale_observations,
)

__all__ = ["DATA_CENTRE_ID", "DATA_CENTRE_STEPS", "VEHICLE_ID", "VEHICLE_STEPS", "DataCentreCoolingEnv",
           "VehicleControlEnv", "register_envs", "rescale_observations"]  # fmt: skip
