"""A NaN or Inf loss stops training with a clear error, before any optimizer step."""

import pytest
import torch
from tensordict import TensorDict

from cppomdp_rl import EnvConfig
from cppomdp_rl.learners.dqn import DQNConfig, DQNLearner, NonFiniteLoss


def filled_learner(reward: float) -> DQNLearner:
    cfg = EnvConfig(task="muling", channel="oracle")
    learner = DQNLearner("robot", DQNConfig(batch_size=8, warmup=8, updates_per_batch=1), cfg)
    n = 16
    obs = torch.randint(0, 4, (n, 4, 12, 12), dtype=torch.uint8)
    learner.buffer.extend(TensorDict({
        ("robot", "observation"): obs, ("robot", "action"): torch.randint(4, (n,)),
        ("next", "robot", "observation"): obs, ("next", "robot", "reward"): torch.full((n, 1), reward),
        ("next", "robot", "done"): torch.zeros(n, 1, dtype=torch.bool),
        ("next", "robot", "terminated"): torch.zeros(n, 1, dtype=torch.bool),
    }, batch_size=[n]))
    return learner


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_non_finite_loss_raises_and_leaves_the_weights(bad):
    learner = filled_learner(bad)
    before = [p.detach().clone() for p in learner.greedy.parameters()]
    with pytest.raises(NonFiniteLoss, match="robot DQN loss is"):
        learner.update()
    assert all(torch.equal(a, b) for a, b in zip(before, learner.greedy.parameters()))


def test_finite_loss_takes_a_step():
    learner = filled_learner(1.0)
    before = [p.detach().clone() for p in learner.greedy.parameters()]
    assert learner.update() is not None
    assert not all(torch.equal(a, b) for a, b in zip(before, learner.greedy.parameters()))
