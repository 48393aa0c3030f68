"""ε-greedy's random action (sensors.explore_probs): drawn with the configured probabilities, per
buoy, only with probability ε; uniform when unset."""

from __future__ import annotations

import pytest
import torch
from tensordict import TensorDict
from torchrl.envs.utils import ExplorationType, set_exploration_type

from cppomdp_rl.envs import EnvConfig
from cppomdp_rl.learners.dqn import DQNConfig, DQNLearner


def explored_actions(probs, eps, B=4000):
    cfg = EnvConfig(task="debris", channel="distributed")
    learner = DQNLearner("sensors", DQNConfig(explore_probs=probs, width=4), cfg)
    learner.egreedy.eps.fill_(eps)
    obs = torch.zeros(B, cfg.n_sensors, 5, cfg.N, cfg.N, dtype=torch.uint8)
    td = TensorDict({("sensors", "observation"): obs}, batch_size=[B])
    torch.manual_seed(0)
    with set_exploration_type(ExplorationType.RANDOM):
        learner.explore(td)
    greedy = td.get(("sensors", "action_value")).argmax(-1)
    return td.get(("sensors", "action")), greedy


@pytest.mark.parametrize("p_tx", [1 / 9, 0.5])
def test_random_actions_follow_explore_probs(p_tx):
    action, _ = explored_actions([1 - p_tx, p_tx], eps=1.0)
    assert action.shape == (4000, 9)
    rate = action.float().mean().item()  # 36 000 draws: standard error < 0.003
    assert abs(rate - p_tx) < 0.01, rate


def test_explore_probs_only_replace_an_eps_fraction():
    action, greedy = explored_actions([0.0, 1.0], eps=0.3)  # every random action transmits
    replaced = action != greedy
    # a replaced action is always 1; the replaced fraction is ε × P(greedy = 0)
    assert (action[replaced] == 1).all()
    frac = replaced.float().mean().item()
    expected = 0.3 * (greedy == 0).float().mean().item()
    assert abs(frac - expected) < 0.015, (frac, expected)


def test_explore_probs_of_the_wrong_length_are_rejected():
    cfg = EnvConfig(task="debris", channel="distributed")
    with pytest.raises(ValueError, match=r"^sensors\.explore_probs="):
        DQNLearner("sensors", DQNConfig(explore_probs=[0.2, 0.3, 0.5]), cfg)
    with pytest.raises(ValueError, match=r"^robot\.explore_probs="):
        DQNConfig(explore_probs=[0.5, 0.6, 0.0, 0.0]).validate("robot")
