"""The Gymnasium environments (issue 17 item 3): registration on ``import flexbiped.envs``,
Gymnasium's own checker, 1000 random steps, what the observation holds, what each action mode
does to the robot, the documented reward levels, and the per-episode randomisation."""

import subprocess
import sys

import mujoco
import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import flexbiped.envs  # noqa: E402  (registers the ids)
from flexbiped.envs import FlexbipedEnv  # noqa: E402
from flexbiped.model.names import FLEX_JOINTS  # noqa: E402


def test_registered_ids_pass_check_env():
    from gymnasium.utils.env_checker import check_env

    assert set(flexbiped.envs.ENV_IDS) <= set(gym.registry)
    env = gym.make("flexbiped/Walk-v0")
    check_env(env.unwrapped)  # raises on any API violation
    env.close()


def test_random_actions_1000_steps():
    env = gym.make("flexbiped/Walk-v0")
    obs, info = env.reset(seed=1)
    ends = 0
    for _ in range(1000):
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs) and np.isfinite(r)
        if term or trunc:
            ends += 1
            obs, info = env.reset()
    env.close()
    assert ends <= 10


def test_stand_torque_mode_passes_check_env():
    from gymnasium.utils.env_checker import check_env

    env = FlexbipedEnv("stand", "torque")
    check_env(env)
    assert env.action_space.shape == (12,)


def test_observation_is_the_measurement():
    env = FlexbipedEnv("walk", "residual", randomize=False)
    obs, _ = env.reset(seed=0)
    m = env.rig.loop.measurement
    np.testing.assert_allclose(obs[0:12], m.q, atol=1e-6)  # float32
    np.testing.assert_allclose(obs[24:26], m.laser, atol=1e-6)
    assert obs[26] == obs[27] == 1.0
    # the velocity estimate is the controller's (same filter, same encoder samples)
    np.testing.assert_allclose(obs[12:24], env.rig.controller.velocity.v, atol=1e-5)
    # (almost) every laser reading lost: zeros and validity 0
    obs, _ = env.reset(seed=0, options={"laser_dropout": 0.999999})
    obs, *_ = env.step(np.zeros(2))
    assert np.all(obs[24:28] == 0.0)


def test_zero_residual_walks_with_the_documented_reward():
    env = FlexbipedEnv("walk", "residual", randomize=False)
    env.reset(seed=0)
    rewards, errors = [], []
    while True:
        _, r, term, trunc, info = env.step(np.zeros(2))
        rewards.append(r)
        errors.append(info["cog_error_m"])
        if term or trunc:
            break
    assert trunc and not term  # flexbiped's controller walks the whole pattern
    assert len(rewards) == 1260  # (8 steps' pattern + 1 s) at 100 Hz, after the 1 s warm-up
    assert 0.55 < np.mean(rewards) < 0.7  # the reward module's "≈ 0.62"
    assert 0.03 < np.sqrt(np.mean(np.square(errors))) < 0.04  # its "35 mm"


def test_residual_moves_the_true_cog():
    """A held +1 x action (+20 mm COG offset) moves the true COG forward by about that."""
    x = {}
    for a in (0.0, 1.0):
        env = FlexbipedEnv("stand", "residual", randomize=False)
        env.reset(seed=0)
        for _ in range(40):  # 0.4 s: before the push has moved much (it starts at reset)
            env.step(np.array([a, 0.0]))
        x[a] = env.rig.truth.com(env.rig.data)[0]
    assert 0.012 < x[1.0] - x[0.0] < 0.028


def test_torque_mode_applies_the_torques_and_falls():
    env = FlexbipedEnv("stand", "torque", randomize=False)
    env.reset(seed=0)
    steps, term = 0, False
    while not term and steps < 200:
        _, r, term, trunc, info = env.step(np.full(12, 0.5))
        np.testing.assert_allclose(env.rig.data.ctrl, 0.5 * env.rig.controller.tau_max)
        steps += 1
    assert term and r == -10.0 and "fall_reason" in info
    assert steps < 150  # constant torques, no feedback: down within 1.5 s


def test_randomisation_by_seed_and_options():
    env = FlexbipedEnv("walk", "residual")
    o1, i1 = env.reset(seed=7)
    o2, i2 = env.reset(seed=7)
    assert i1 == i2 and np.array_equal(o1, o2)
    _, i3 = env.reset(seed=8)
    assert i3["ankle_stiffness_scale"] != i1["ankle_stiffness_scale"]
    assert 0.7 <= i3["ankle_stiffness_scale"] <= 1.3 and 0 <= i3["laser_dropout"] <= 0.05

    def k_theta(e):
        m = e.rig.model
        j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, FLEX_JOINTS[0])
        return float(m.jnt_stiffness[j])

    env.reset(seed=7, options={"ankle_stiffness_scale": 1.0})
    k1 = k_theta(env)
    _, info = env.reset(seed=7, options={"ankle_stiffness_scale": 0.8})
    assert info["ankle_stiffness_scale"] == 0.8
    assert k_theta(env) == pytest.approx(0.8 * k1, rel=1e-12)
    assert env.cfg.sensors.laser.dropout == info["laser_dropout"]
    with pytest.raises(Exception, match="unknown reset option"):
        env.reset(options={"stiffness": 1.0})


def test_import_flexbiped_does_not_import_gymnasium():
    code = ("import sys, flexbiped, flexbiped.cli, flexbiped.sim.walk, flexbiped.bench.timing; "
            "bad = [m for m in ('gymnasium', 'mcap') if m in sys.modules]; assert not bad, bad")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr


def test_bench_env_steps(monkeypatch):
    from flexbiped.bench.timing import env_steps
    from flexbiped.params import Config, with_overrides

    r = env_steps(with_overrides(Config(), {"gait.steps": 1}), n=50)
    assert r["env_steps_per_s"] > 10 and r["env_control_periods_per_step"] == 10
    monkeypatch.setitem(sys.modules, "gymnasium", None)  # as if not installed
    r = env_steps(Config(), n=50)
    assert r["env_steps_per_s"] is None and "gymnasium not installed" in r["env_note"]
