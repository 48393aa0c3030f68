"""n-step TD targets (robot.n_steps): discounted reward sums that stop at the episode's end, the
next observation n slots ahead, and the done flags of the window's last slot."""

from __future__ import annotations

import pytest
import torch

from cppomdp_rl.envs import CPPOMDPEnv, EnvConfig
from cppomdp_rl.learners.dqn import DQNConfig, DQNLearner
from cppomdp_rl.senders import ClosestBlock


def rollout(E=6, T=40, K=12):
    cfg = EnvConfig(task="muling", channel="centralized", N=6, K=K, n_targets=1)
    env = CPPOMDPEnv(cfg, num_envs=E, seed=3)
    sender = ClosestBlock(cfg)
    gen = torch.Generator().manual_seed(0)

    def policy(td):
        td.set(("robot", "action"), torch.randint(4, (E,), generator=gen))
        return sender(td)

    return cfg, env.rollout(T, policy, break_when_any_done=False, auto_reset=True)


@pytest.mark.parametrize("n", [2, 5])
def test_n_step_transitions_match_a_direct_computation(n):
    cfg, batch = rollout()
    gamma = 0.9
    learner = DQNLearner("robot", DQNConfig(n_steps=n, gamma=gamma), cfg)
    one = DQNLearner("robot", DQNConfig(gamma=gamma), cfg).transitions(batch).reshape(batch.shape)
    out = learner.transitions(batch).reshape(batch.shape)
    r = one.get(("next", "robot", "reward")).squeeze(-1)
    done = one.get(("next", "robot", "done")).squeeze(-1)
    E, T = batch.shape
    assert done.any(), "the rollout must cross episode ends"
    for e in range(E):
        for t in range(T):
            ret, j = 0.0, 0
            while True:  # r_t + γ r_{t+1} + … until n terms, the batch's end, or a done slot
                ret += gamma**j * float(r[e, t + j])
                if done[e, t + j] or j + 1 == n or t + j + 1 == T:
                    break
                j += 1
            assert int(out["steps_to_next_obs"][e, t]) == j + 1
            assert float(out["next", "robot", "reward"][e, t]) == pytest.approx(ret, abs=1e-5)
            assert torch.equal(out["next", "robot", "observation"][e, t], one["next", "robot", "observation"][e, t + j])
            for f in ("done", "terminated"):
                assert bool(out["next", "robot", f][e, t]) == bool(one["next", "robot", f][e, t + j])


def test_n_step_loss_uses_gamma_to_the_n():
    """The TD0 estimator reads steps_to_next_obs: a 3-step sample bootstraps with γ^3."""
    cfg, batch = rollout(E=4, T=20)
    learner = DQNLearner("robot", DQNConfig(n_steps=3, gamma=0.5), cfg)
    data = learner.transitions(batch)
    est = learner.loss.value_estimator
    with torch.no_grad():
        target = est.value_estimate(data.clone()).squeeze(-1)
        next_v = learner.loss.target_value_network_params.to_module(learner.greedy)
        with next_v:
            q_next = learner.greedy(data.get("next").clone())["robot", "chosen_action_value"]
    not_term = ~data.get(("next", "robot", "terminated")).squeeze(-1)
    expected = data.get(("next", "robot", "reward")).squeeze(-1) + not_term * 0.5 ** data["steps_to_next_obs"] * q_next.squeeze(-1)
    assert torch.allclose(target, expected, atol=1e-5)
    assert (data["steps_to_next_obs"] == 3).any() and (data["steps_to_next_obs"] < 3).any()


def test_sensors_reject_n_steps():
    with pytest.raises(ValueError, match=r"sensors\.n_steps=3"):
        DQNConfig(n_steps=3).validate("sensors")
