"""Two small continuous-control environments for the tutorial's application examples.

The tutorial sketches a data-centre cooling task (temperature 75.0, power use 100.0,
fan speed and cooling power in ``[0, 1]``) and a car with three actions (steering,
acceleration, braking) but gives no environment to train on. These are small,
readable gymnasium 1.x environments with those states and actions, built so that a
good policy must *react* to what it observes: a fixed action does measurably worse.

Both report observations in physical units (degrees, kW, metres, m/s) with finite
float32 bounds, so ``gymnasium.wrappers.RescaleObservation`` can map them onto the
small range neural networks prefer; ``rescale_observations`` does that with float32
target bounds (plain Python floats there make gymnasium warn that it lowered their
precision).

Importing this module registers ``ddpg_tf/DataCentreCooling-v0`` and
``ddpg_tf/VehicleControl-v0`` for ``gymnasium.make``.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.wrappers import RescaleObservation

DATA_CENTRE_ID = "ddpg_tf/DataCentreCooling-v0"
VEHICLE_ID = "ddpg_tf/VehicleControl-v0"
DATA_CENTRE_STEPS = 200
VEHICLE_STEPS = 200


def _check_action(action: Any, space: spaces.Box) -> np.ndarray:
    """The action as a finite float array of the space's shape, clipped into the box.

    A wrong shape or a NaN is a bug in the caller, so it raises instead of being
    silently broadcast or propagated into the state. Values slightly outside the
    box (e.g. after adding exploration noise without clipping) are clipped, as
    physical actuators saturate.
    """
    array = np.asarray(action, dtype=np.float64)
    if array.shape != space.shape:
        raise ValueError(f"action must have shape {space.shape}, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"action contains NaN or inf: {array}")
    return np.clip(array, space.low, space.high)


def rescale_observations(env: gymnasium.Env, low: float = -1.0, high: float = 1.0) -> RescaleObservation:
    """``env`` with every observation component mapped linearly from its bounds onto ``[low, high]``.

    The target bounds are built in the observation space's own dtype: given Python
    floats, ``RescaleObservation`` makes float64 arrays and gymnasium then warns that
    their precision was lowered to the space's float32.
    """
    space = env.observation_space
    if not isinstance(space, spaces.Box) or not np.all(np.isfinite(space.low) & np.isfinite(space.high)):
        raise ValueError(f"rescaling needs a Box observation space with finite bounds, got {space}")
    return RescaleObservation(env, np.full(space.shape, low, space.dtype), np.full(space.shape, high, space.dtype))


class DataCentreCoolingEnv(gymnasium.Env):
    """Keep a server room in its temperature band while using as little power as possible.

    One step is 15 minutes; a day is 96 steps, so a 200-step episode spans about
    two days of a varying IT heat load and outside temperature.

    Observation (physical units, float32):
        0 temperature (deg F, starts at 75.0), 1 power use of the cooling plant (kW,
        starts at 100.0), 2 IT heat load (kW), 3 outside temperature (deg F),
        4-5 sin and cos of the time of day, 6-7 the fan speed and cooling power now in
        force (the previous action; ``START_SETTINGS`` after a reset), which the
        switching cost depends on.
    Action: ``[fan_speed, cooling_power]``, each in ``[0, 1]``.

    Dynamics, per step:
        temperature += heat_gain * load / nominal_load          (servers heat the room)
                       - cooling_gain * cooling * fan            (cold air needs airflow)
                       + leak * (outside - temperature)          (walls drift to outside)
        power = base + fan_cost * fan**3 + cooling_cost * cooling * chiller_factor(outside)

    Fan power grows with the cube of fan speed (the fan affinity law) while the cooling
    it delivers grows only linearly, so the cheapest way to remove a given amount of heat
    depends on the load: a policy that adapts beats every fixed setting.

    Reward per step: ``-(power / 100) - comfort_weight * excess
    - switching_cost * (|fan - previous_fan| + |cooling - previous_cooling|)``, where
    ``excess`` is how far (deg F) the temperature is outside ``target +/-
    comfort_half_width``. The unit of reward is 100 kW for one 15-minute step (25 kWh),
    so ``comfort_weight`` is in reward units per deg F and ``switching_cost`` in reward
    units per full-range change of one setting: the default 0.5 charges a swing of the
    fan from off to full as much as 50 kW for a quarter of an hour (12.5 kWh) of wear.
    Without it (``switching_cost=0``) nothing in the reward tells a controller that
    cycling fans and chillers every quarter of an hour is bad, and the policies DDPG
    learns then change their settings far more from step to step (notebook 09
    measures both).

    The episode never terminates; ``gymnasium.make`` cuts it after 200 steps
    (``truncated``), a time limit rather than a failure.
    """

    metadata: dict[str, Any] = {"render_modes": []}

    STEPS_PER_DAY = 96
    START_TEMPERATURE = 75.0
    START_POWER = 100.0
    START_SETTINGS = (0.5, 0.5)  # fan speed and cooling power in force before the first step
    NOMINAL_LOAD = 100.0

    def __init__(
        self,
        target_temperature: float = 72.0,
        comfort_half_width: float = 3.0,
        comfort_weight: float = 0.5,
        heat_gain: float = 1.5,
        cooling_gain: float = 4.0,
        leak: float = 0.02,
        base_power: float = 30.0,
        fan_cost: float = 50.0,
        cooling_cost: float = 100.0,
        load_amplitude: float = 0.35,
        load_noise: float = 0.03,
        switching_cost: float = 0.5,
    ) -> None:
        positive = dict(comfort_half_width=comfort_half_width, heat_gain=heat_gain, cooling_gain=cooling_gain,
                        fan_cost=fan_cost, cooling_cost=cooling_cost)  # fmt: skip
        for name, value in positive.items():
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive finite number, got {value}")
        for name, value in dict(comfort_weight=comfort_weight, leak=leak, base_power=base_power,
                                load_noise=load_noise, switching_cost=switching_cost).items():  # fmt: skip
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"{name} must be a non-negative finite number, got {value}")
        if not 0.0 <= load_amplitude < 1.0:
            raise ValueError(f"load_amplitude must be in [0, 1), got {load_amplitude}")
        if leak >= 1.0:
            raise ValueError(f"leak must be below 1 (a fraction per step), got {leak}")
        if not 50.0 < target_temperature < 100.0:
            raise ValueError(
                f"target_temperature must be a server-room value in (50, 100) deg F, got {target_temperature}"
            )
        self.target_temperature = float(target_temperature)
        self.comfort_half_width = float(comfort_half_width)
        self.comfort_weight = float(comfort_weight)
        self.heat_gain = float(heat_gain)
        self.cooling_gain = float(cooling_gain)
        self.leak = float(leak)
        self.base_power = float(base_power)
        self.fan_cost = float(fan_cost)
        self.cooling_cost = float(cooling_cost)
        self.load_amplitude = float(load_amplitude)
        self.load_noise = float(load_noise)
        self.switching_cost = float(switching_cost)

        self.action_space = spaces.Box(low=np.zeros(2, np.float32), high=np.ones(2, np.float32), dtype=np.float32)
        # Finite bounds: the state is clipped into them, and RescaleObservation can use them.
        self.obs_low = np.array([40.0, 0.0, 0.0, 40.0, -1.0, -1.0, 0.0, 0.0], dtype=np.float32)
        max_power = 2.5 * (base_power + fan_cost + cooling_cost)
        self.obs_high = np.array([130.0, max_power, 250.0, 120.0, 1.0, 1.0, 1.0, 1.0], dtype=np.float32)
        self.observation_space = spaces.Box(self.obs_low, self.obs_high, dtype=np.float32)

        self.temperature = self.START_TEMPERATURE
        self.power = self.START_POWER
        self.settings = np.array(self.START_SETTINGS, dtype=np.float64)
        self.step_count = 0
        self._last_switching = 0.0
        self._load_mean = self.NOMINAL_LOAD
        self._load_phase = 0.0
        self._load_wobble = 0.0
        self._outside_mean = 85.0
        self._outside_phase = 0.0

    # --- exogenous inputs: what the weather and the servers do ---
    def _phase(self) -> float:
        return 2.0 * math.pi * self.step_count / self.STEPS_PER_DAY

    def it_load(self) -> float:
        """IT heat load (kW) now: a daily cycle around this episode's mean plus slow noise."""
        cycle = 1.0 + self.load_amplitude * math.sin(self._phase() + self._load_phase)
        return float(np.clip(self._load_mean * (cycle + self._load_wobble), 0.0, self.obs_high[2]))

    def outside_temperature(self) -> float:
        """Outside air temperature (deg F) now: a daily cycle around this episode's mean."""
        return self._outside_mean + 8.0 * math.sin(self._phase() + self._outside_phase)

    def chiller_factor(self, outside: float) -> float:
        """Chillers work harder (use more power per unit of cooling) when it is hot outside."""
        return 1.0 + 0.02 * (outside - 80.0)

    def plant_power(self, fan: float, cooling: float, outside: float) -> float:
        """Power use (kW) of the cooling plant for these settings."""
        return self.base_power + self.fan_cost * fan**3 + self.cooling_cost * cooling * self.chiller_factor(outside)

    def _obs(self) -> np.ndarray:
        phase = self._phase()
        obs = np.array(
            [self.temperature, self.power, self.it_load(), self.outside_temperature(),
             math.sin(phase), math.cos(phase), self.settings[0], self.settings[1]],  # fmt: skip
            dtype=np.float32,
        )
        return np.clip(obs, self.obs_low, self.obs_high)

    def _info(self) -> dict[str, float]:
        return {
            "temperature": self.temperature,
            "power": self.power,
            "it_load": self.it_load(),
            "outside_temperature": self.outside_temperature(),
            "in_comfort_band": float(abs(self.temperature - self.target_temperature) <= self.comfort_half_width),
            "switching": self._last_switching,
        }

    # --- gymnasium API ---
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        rng = self.np_random
        self.step_count = 0
        self.temperature = self.START_TEMPERATURE
        self.power = self.START_POWER
        self.settings = np.array(self.START_SETTINGS, dtype=np.float64)
        self._last_switching = 0.0
        self._load_mean = float(rng.uniform(80.0, 120.0))
        self._load_phase = float(rng.uniform(0.0, 2.0 * math.pi))
        self._load_wobble = 0.0
        self._outside_mean = float(rng.uniform(75.0, 90.0))
        self._outside_phase = float(rng.uniform(0.0, 2.0 * math.pi))
        return self._obs(), self._info()

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        settings = _check_action(action, self.action_space)
        fan, cooling = settings
        # Total change of the two settings (each as a fraction of its range): the wear of cycling.
        self._last_switching = float(np.abs(settings - self.settings).sum())
        self.settings = settings
        outside = self.outside_temperature()
        heat = self.heat_gain * self.it_load() / self.NOMINAL_LOAD
        removed = self.cooling_gain * cooling * fan
        drift = self.leak * (outside - self.temperature)
        self.temperature = float(np.clip(self.temperature + heat - removed + drift, self.obs_low[0], self.obs_high[0]))
        self.power = float(self.plant_power(fan, cooling, outside))

        excess = max(0.0, abs(self.temperature - self.target_temperature) - self.comfort_half_width)
        reward = -self.power / 100.0 - self.comfort_weight * excess - self.switching_cost * self._last_switching

        self.step_count += 1
        # Slow random wobble of the load (an AR(1) process) so no two days are alike.
        self._load_wobble = 0.9 * self._load_wobble + self.load_noise * float(self.np_random.normal())
        return self._obs(), float(reward), False, False, self._info()


class VehicleControlEnv(gymnasium.Env):
    """Drive a car along a winding lane at a target speed, with three separate controls.

    A kinematic bicycle model, one step is 0.1 s. The road's curvature changes with
    the distance travelled; the target speed changes at random times.

    Observation (float32): 0 lateral offset from the lane centre (m, positive = left),
        1 heading error (rad, positive = pointing left of the road), 2 speed (m/s),
        3 target speed (m/s), 4 road curvature here (1/m, positive = bending left),
        5 road curvature 20 m ahead (1/m).
    Action: ``[steering, acceleration, braking]`` with steering in ``[-1, 1]``
        (positive turns left) and acceleration and braking each in ``[0, 1]``: the
        per-dimension bounds of the tutorial's car example.

    Reward per step on the road: ``1 - 0.5 * (offset / half_width)**2
    - 0.4 * min(((speed - target) / target)**2, 1) - 0.1 * effort``, in ``[0, 1]``.
    Leaving the road (``|offset| > half_width``) is a real failure: the episode
    *terminates* with reward ``-10``. Otherwise ``gymnasium.make`` truncates it after
    200 steps (20 s).
    """

    metadata: dict[str, Any] = {"render_modes": []}

    DT = 0.1
    WHEELBASE = 2.7
    MAX_STEER = 0.3  # rad at steering = 1
    MAX_ACCEL = 3.0  # m/s^2 at acceleration = 1
    MAX_BRAKE = 8.0  # m/s^2 at braking = 1
    MAX_SPEED = 40.0
    LOOKAHEAD = 20.0
    CRASH_REWARD = -10.0

    def __init__(self, road_half_width: float = 2.0, max_curvature: float = 0.02, drag: float = 0.0015) -> None:
        if not (math.isfinite(road_half_width) and road_half_width > 0):
            raise ValueError(f"road_half_width must be a positive finite number, got {road_half_width}")
        if not (math.isfinite(max_curvature) and 0.0 <= max_curvature < 0.2):
            raise ValueError(f"max_curvature must be in [0, 0.2) 1/m, got {max_curvature}")
        if not (math.isfinite(drag) and drag >= 0):
            raise ValueError(f"drag must be a non-negative finite number, got {drag}")
        self.road_half_width = float(road_half_width)
        self.max_curvature = float(max_curvature)
        self.drag = float(drag)

        self.action_space = spaces.Box(
            low=np.array([-1.0, 0.0, 0.0], np.float32), high=np.array([1.0, 1.0, 1.0], np.float32), dtype=np.float32
        )
        offset_limit = 2.0 * self.road_half_width + self.MAX_SPEED * self.DT
        curvature_limit = max(self.max_curvature, 1e-3)
        self.obs_low = np.array([-offset_limit, -math.pi, 0.0, 0.0, -curvature_limit, -curvature_limit], np.float32)
        self.obs_high = np.array([offset_limit, math.pi, self.MAX_SPEED, 30.0, curvature_limit, curvature_limit],
                                 np.float32)  # fmt: skip
        self.observation_space = spaces.Box(self.obs_low, self.obs_high, dtype=np.float32)

        self.offset = 0.0
        self.heading = 0.0
        self.speed = 0.0
        self.target_speed = 15.0
        self.distance = 0.0
        self._road_wavelengths = np.array([150.0, 70.0])
        self._road_phases = np.zeros(2)
        self._road_weights = np.array([0.6, 0.4])

    def curvature(self, distance: float) -> float:
        """Road curvature (1/m) at ``distance`` metres along the road: two smooth waves."""
        waves = np.sin(2.0 * np.pi * distance / self._road_wavelengths + self._road_phases)
        return float(self.max_curvature * np.dot(self._road_weights, waves))

    def _obs(self) -> np.ndarray:
        obs = np.array(
            [self.offset, self.heading, self.speed, self.target_speed,
             self.curvature(self.distance), self.curvature(self.distance + self.LOOKAHEAD)],
            dtype=np.float32,
        )  # fmt: skip
        return np.clip(obs, self.obs_low, self.obs_high)

    def _info(self) -> dict[str, float]:
        return {"offset": self.offset, "heading": self.heading, "speed": self.speed,
                "target_speed": self.target_speed, "distance": self.distance}  # fmt: skip

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        rng = self.np_random
        self._road_phases = rng.uniform(0.0, 2.0 * np.pi, size=2)
        self.target_speed = float(rng.uniform(10.0, 20.0))
        self.speed = float(rng.uniform(5.0, 20.0))
        self.offset = float(rng.uniform(-0.5, 0.5))
        self.heading = float(rng.uniform(-0.05, 0.05))
        self.distance = 0.0
        return self._obs(), self._info()

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        steering, acceleration, braking = _check_action(action, self.action_space)
        dt = self.DT
        # Speed: throttle minus brake minus air drag; a car does not reverse by braking.
        accel = self.MAX_ACCEL * acceleration - self.MAX_BRAKE * braking - self.drag * self.speed**2
        self.speed = float(np.clip(self.speed + accel * dt, 0.0, self.MAX_SPEED))
        # Heading relative to the road: the car's yaw rate minus the road's own turning.
        yaw_rate = self.speed / self.WHEELBASE * math.tan(self.MAX_STEER * steering)
        road_turn = self.speed * self.curvature(self.distance)
        self.heading = float((self.heading + (yaw_rate - road_turn) * dt + math.pi) % (2.0 * math.pi) - math.pi)
        self.offset += self.speed * math.sin(self.heading) * dt
        self.distance += self.speed * math.cos(self.heading) * dt
        # Now and then the speed limit changes.
        if self.np_random.uniform() < 0.01:
            self.target_speed = float(self.np_random.uniform(10.0, 20.0))

        terminated = abs(self.offset) > self.road_half_width
        if terminated:
            reward = self.CRASH_REWARD
        else:
            lane_cost = (self.offset / self.road_half_width) ** 2
            speed_cost = min(((self.speed - self.target_speed) / self.target_speed) ** 2, 1.0)
            effort = (steering**2 + acceleration**2 + braking**2) / 3.0
            reward = 1.0 - 0.5 * lane_cost - 0.4 * speed_cost - 0.1 * effort
        return self._obs(), float(reward), bool(terminated), False, self._info()


def register_envs() -> None:
    """Register both environments with gymnasium; calling it again does nothing."""
    registry = gymnasium.envs.registration.registry
    if DATA_CENTRE_ID not in registry:
        gymnasium.register(id=DATA_CENTRE_ID, entry_point="ddpg_tf.envs.applications:DataCentreCoolingEnv",
                           max_episode_steps=DATA_CENTRE_STEPS)  # fmt: skip
    if VEHICLE_ID not in registry:
        gymnasium.register(id=VEHICLE_ID, entry_point="ddpg_tf.envs.applications:VehicleControlEnv",
                           max_episode_steps=VEHICLE_STEPS)  # fmt: skip


register_envs()
