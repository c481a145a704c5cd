"""The course's two custom environments: API conformance, bounds, and dynamics that point the right way."""

from __future__ import annotations

import warnings
from types import SimpleNamespace

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from ddpg_tf.envs import (
    DATA_CENTRE_ID,
    VEHICLE_ID,
    DataCentreCoolingEnv,
    VehicleControlEnv,
    register_envs,
    rescale_observations,
)

ENVS = {"cooling": (DataCentreCoolingEnv, DATA_CENTRE_ID), "vehicle": (VehicleControlEnv, VEHICLE_ID)}


def stepped(env_id: str, action, seed: int = 3, warm_up: int = 0):
    """Reset with ``seed``, take ``warm_up`` neutral steps, then ``action``; return that step's result."""
    env = gym.make(env_id)
    env.reset(seed=seed)
    neutral = (env.action_space.low + env.action_space.high) / 2
    for _ in range(warm_up):
        env.step(neutral)
    return env.step(np.asarray(action, dtype=np.float32))


@pytest.mark.parametrize("name", ENVS)
def test_check_env_passes(name):
    env_class, env_id = ENVS[name]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any checker warning fails the test...
        warnings.filterwarnings("ignore", message=".*render.*")  # ...except "no render modes to test"
        check_env(env_class())
        check_env(gym.make(env_id).unwrapped)


@pytest.mark.parametrize("name", ENVS)
def test_reset_is_reproducible_with_a_seed(name):
    _, env_id = ENVS[name]
    first, second, other = gym.make(env_id), gym.make(env_id), gym.make(env_id)
    obs_a, _ = first.reset(seed=7)
    obs_b, _ = second.reset(seed=7)
    np.testing.assert_array_equal(obs_a, obs_b)
    action = first.action_space.sample()
    for _ in range(20):
        obs_a, reward_a, *_ = first.step(action)
        obs_b, reward_b, *_ = second.step(action)
    np.testing.assert_array_equal(obs_a, obs_b)
    assert reward_a == reward_b
    obs_c, _ = other.reset(seed=8)
    assert not np.array_equal(obs_c, first.reset(seed=7)[0])


@pytest.mark.parametrize("name", ENVS)
def test_observations_are_float32_finite_and_inside_the_space(name):
    _, env_id = ENVS[name]
    env = gym.make(env_id)
    env.action_space.seed(0)
    obs, _ = env.reset(seed=0)
    for _ in range(300):
        assert obs.dtype == np.float32 and np.all(np.isfinite(obs)) and env.observation_space.contains(obs)
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        assert np.isfinite(reward)
        if terminated or truncated:
            obs, _ = env.reset()


def test_action_bounds_are_as_stated():
    cooling = DataCentreCoolingEnv().action_space
    np.testing.assert_array_equal(cooling.low, [0.0, 0.0])
    np.testing.assert_array_equal(cooling.high, [1.0, 1.0])
    vehicle = VehicleControlEnv().action_space
    np.testing.assert_array_equal(vehicle.low, [-1.0, 0.0, 0.0])
    np.testing.assert_array_equal(vehicle.high, [1.0, 1.0, 1.0])
    assert cooling.dtype == vehicle.dtype == np.float32


def test_cooling_starts_at_the_tutorial_values():
    obs, info = DataCentreCoolingEnv().reset(seed=0)
    assert obs[0] == 75.0 and obs[1] == 100.0
    assert info["temperature"] == 75.0 and info["power"] == 100.0


def test_more_cooling_gives_a_lower_temperature_next_step():
    low, *_ = stepped(DATA_CENTRE_ID, [0.8, 0.1])
    high, *_ = stepped(DATA_CENTRE_ID, [0.8, 0.9])
    assert high[0] < low[0] - 1.0


def test_more_fan_gives_higher_power_and_more_airflow():
    slow, *_ = stepped(DATA_CENTRE_ID, [0.2, 0.5])
    fast, *_ = stepped(DATA_CENTRE_ID, [0.9, 0.5])
    assert fast[1] > slow[1]  # power use
    assert fast[0] < slow[0]  # the same cooling moves more heat with more air


def test_cooling_reward_trades_temperature_against_power():
    env = DataCentreCoolingEnv()
    env.reset(seed=0)
    env.temperature = 72.0  # at the target, settings unchanged: only power costs
    env.settings = np.array([0.6, 0.4])
    _, reward, *_ = env.step(np.array([0.6, 0.4], np.float32))
    assert abs(env.temperature - 72.0) < 3.0
    assert reward == pytest.approx(-env.power / 100.0)
    env.temperature = 90.0  # far too hot: 15 deg F or so outside the band
    _, hot_reward, *_ = env.step(np.array([0.0, 0.0], np.float32))
    assert hot_reward < -env.power / 100.0 - 5.0


def test_switching_costs_the_change_of_both_settings():
    env = DataCentreCoolingEnv(switching_cost=0.5)
    env.reset(seed=4)
    env.step(np.array([0.6, 0.4], np.float32))
    env.temperature = 72.0  # stays inside the comfort band: only power and switching cost
    obs, reward, *_, info = env.step(np.array([0.9, 0.1], np.float32))
    assert info["switching"] == pytest.approx(0.6)
    np.testing.assert_allclose(obs[6:], [0.9, 0.1], atol=1e-6)  # the settings in force are observed
    assert reward == pytest.approx(-env.power / 100.0 - 0.5 * 0.6)
    *_, info = env.step(np.array([0.9, 0.1], np.float32))
    assert info["switching"] == 0.0


def test_the_first_step_switches_from_the_start_settings():
    env = DataCentreCoolingEnv(switching_cost=1.0)
    obs, _ = env.reset(seed=0)
    np.testing.assert_array_equal(obs[6:], DataCentreCoolingEnv.START_SETTINGS)
    *_, info = env.step(np.array([1.0, 0.0], np.float32))
    assert info["switching"] == pytest.approx(1.0)


def test_with_the_default_switching_cost_steady_settings_beat_flipping_ones():
    """Flipping between two settings scores worse than holding their mean; without the cost it need not."""

    def total(env, actions):
        env.reset(seed=5)
        return sum(env.step(np.asarray(action, np.float32))[1] for action in actions)

    flipping = [[1.0, 1.0], [0.4, 0.4]] * 100
    steady = [[0.7, 0.7]] * 200
    default = DataCentreCoolingEnv()
    assert default.switching_cost > 0
    assert total(default, steady) > total(default, flipping) + 50
    free = DataCentreCoolingEnv(switching_cost=0.0)
    assert total(free, flipping) - total(free, steady) > total(default, flipping) - total(default, steady) + 50


def test_rescaled_observations_lie_in_float32_bounds_without_a_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for _, env_id in ENVS.values():
            env = rescale_observations(gym.make(env_id))
            assert env.observation_space.low.dtype == np.float32
            np.testing.assert_array_equal(env.observation_space.low, -1.0)
            np.testing.assert_array_equal(env.observation_space.high, 1.0)
            obs, _ = env.reset(seed=0)
            raw = env.unwrapped._obs()
            span = env.unwrapped.obs_high - env.unwrapped.obs_low
            np.testing.assert_allclose(obs, 2 * (raw - env.unwrapped.obs_low) / span - 1, atol=1e-5)
            assert obs.dtype == np.float32 and env.observation_space.contains(obs)


def test_rescaling_refuses_unbounded_observations():
    for space in (gym.spaces.Box(-np.inf, np.inf, (2,), np.float32), gym.spaces.Discrete(3)):
        with pytest.raises(ValueError, match="finite bounds"):
            rescale_observations(SimpleNamespace(observation_space=space))


def test_braking_slows_the_car():
    coasting, *_ = stepped(VEHICLE_ID, [0.0, 0.0, 0.0], warm_up=1)
    braking, *_ = stepped(VEHICLE_ID, [0.0, 0.0, 1.0], warm_up=1)
    accelerating, *_ = stepped(VEHICLE_ID, [0.0, 1.0, 0.0], warm_up=1)
    assert braking[2] < coasting[2] < accelerating[2]


def test_steering_left_turns_the_heading_left():
    left, *_ = stepped(VEHICLE_ID, [1.0, 0.0, 0.0])
    straight, *_ = stepped(VEHICLE_ID, [0.0, 0.0, 0.0])
    right, *_ = stepped(VEHICLE_ID, [-1.0, 0.0, 0.0])
    assert right[1] < straight[1] < left[1]
    assert left[1] > 0 > right[1]  # a full lock outweighs the road's own bend in one step


def test_leaving_the_road_terminates_with_a_penalty():
    env = gym.make(VEHICLE_ID)
    env.reset(seed=0)
    for step in range(200):  # noqa: B007 - the step count is checked after the loop
        _, reward, terminated, truncated, info = env.step(np.array([1.0, 1.0, 0.0], np.float32))
        if terminated:
            break
    assert terminated and not truncated and step < 100
    assert reward == VehicleControlEnv.CRASH_REWARD
    assert abs(info["offset"]) > env.unwrapped.road_half_width


@pytest.mark.parametrize("name", ENVS)
@pytest.mark.parametrize(
    "bad_action, message",
    [(np.zeros(5), "shape"), (np.zeros((1, 1)), "shape"), (None, "NaN"), (np.inf, "NaN")],
    ids=["too-long", "2-d", "nan", "inf"],
)
def test_bad_actions_raise_a_clear_error(name, bad_action, message):
    env_class, _ = ENVS[name]
    env = env_class()
    env.reset(seed=0)
    if bad_action is None or np.isscalar(bad_action):  # a NaN / inf in an otherwise valid action
        action = np.full(env.action_space.shape, 0.5, np.float32)
        action[0] = np.nan if bad_action is None else bad_action
        bad_action = action
    with pytest.raises(ValueError, match=message):
        env.step(bad_action)


@pytest.mark.parametrize("name", ENVS)
def test_the_time_limit_truncates_rather_than_terminates(name):
    _, env_id = ENVS[name]
    env = gym.make(env_id)
    assert env.spec.max_episode_steps == 200
    env.reset(seed=1)
    # A safe policy for each: mid cooling / drive straight, slowly.
    action = np.array([0.7, 0.6], np.float32) if name == "cooling" else np.array([0.0, 0.0, 0.0], np.float32)
    for step in range(1, 201):
        _, _, terminated, truncated, _ = env.step(action if name == "cooling" else _lane_keeper(env))
        assert not terminated
        assert truncated == (step == 200)


def _lane_keeper(env) -> np.ndarray:
    """A small proportional controller that keeps the car on the road (used to reach the time limit)."""
    car = env.unwrapped
    steer = -0.5 * car.offset - 2.0 * car.heading + car.WHEELBASE * car.curvature(car.distance) / car.MAX_STEER
    speed_error = car.target_speed - car.speed
    return np.array([np.clip(steer, -1, 1), np.clip(0.5 * speed_error, 0, 1), np.clip(-0.3 * speed_error, 0, 1)],
                    np.float32)  # fmt: skip


def test_bad_constructor_arguments_raise():
    with pytest.raises(ValueError, match="comfort_half_width"):
        DataCentreCoolingEnv(comfort_half_width=0.0)
    with pytest.raises(ValueError, match="switching_cost"):
        DataCentreCoolingEnv(switching_cost=-0.1)
    with pytest.raises(ValueError, match="load_amplitude"):
        DataCentreCoolingEnv(load_amplitude=1.5)
    with pytest.raises(ValueError, match="road_half_width"):
        VehicleControlEnv(road_half_width=-1.0)


def test_registering_twice_is_harmless():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        register_envs()
        register_envs()
    assert gym.make(DATA_CENTRE_ID).spec.id == DATA_CENTRE_ID
