"""PQN (learners/pqn.py): Q(λ) returns by hand, its update on a hand-made batch, its config, and a
run end to end whose config.yaml reloads as PQN's."""

from __future__ import annotations

import pytest
import torch
from _pipeline import compose_cfg
from tensordict import TensorDict

from cppomdp_rl.envs import EnvConfig
from cppomdp_rl.learners import config_class_of, make_learner
from cppomdp_rl.learners.dqn import DQNConfig
from cppomdp_rl.learners.pqn import PQNConfig, PQNLearner, q_lambda_returns

G, L = 0.9, 0.5


def returns(done_at=None, terminated=False):
    r, nxt = torch.tensor([[1.0, 2.0, 3.0]]), torch.tensor([[10.0, 20.0, 30.0]])
    done = torch.zeros(1, 3, dtype=torch.bool)
    if done_at is not None:
        done[0, done_at] = True
    return q_lambda_returns(r, done & terminated, done, nxt, G, L)[0].tolist()


def test_q_lambda_returns_by_hand():
    g2 = 3 + G * 30  # the batch's last slot bootstraps fully
    g1 = 2 + G * ((1 - L) * 20 + L * g2)
    assert returns() == pytest.approx([1 + G * ((1 - L) * 10 + L * g1), g1, g2])
    # an episode that ends at slot 1: its return stops there (no bootstrap when terminated, its own
    # next state's value when truncated), and slot 0 chains into it only
    for terminated, g1 in ((True, 2.0), (False, 2 + G * 20)):
        assert returns(1, terminated) == pytest.approx([1 + G * ((1 - L) * 10 + L * g1), g1, g2])


def test_lambda_zero_is_one_step_q_learning():
    r, nxt = torch.rand(4, 6), torch.rand(4, 6)
    done = torch.rand(4, 6) < 0.2
    out = q_lambda_returns(r, done, done, nxt, G, 0.0)
    torch.testing.assert_close(out, r + G * (~done).float() * nxt)


def batch(B=8, T=5, N=12, seed=0):
    g = torch.Generator().manual_seed(seed)
    obs = torch.randint(0, 3, (B, T, 4, N, N), generator=g, dtype=torch.uint8)
    flags = torch.zeros(B, T, 1, dtype=torch.bool)
    return TensorDict({("robot", "observation"): obs, ("robot", "action"): torch.randint(4, (B, T), generator=g),
                       ("next", "robot", "observation"): obs.roll(-1, 1), ("next", "robot", "reward"): torch.rand(B, T, 1, generator=g),
                       ("next", "terminated"): flags, ("next", "done"): flags.clone()}, batch_size=[B, T])


def test_the_update_fits_the_returns_and_takes_epochs_times_minibatches_steps():
    torch.manual_seed(0)
    cfg = PQNConfig(network="mlp", lr=1e-3, gamma=0.0, pqn_lambda=0.0, pqn_epochs=3, pqn_minibatches=2)
    learner = make_learner("robot", cfg, EnvConfig())
    assert isinstance(learner, PQNLearner) and learner.update() is None  # nothing collected yet
    data = batch()
    losses = []
    for _ in range(20):  # γ = 0: the target is the reward itself
        learner.add(data)
        losses.append(learner.update())
    assert learner.grad_steps == 20 * 3 * 2
    assert losses[-1] < 0.5 * losses[0]


def test_pqn_is_chosen_in_the_config_and_refused_where_it_does_not_apply():
    cfg = compose_cfg("+experiment=oc_muling", "budget=smoke", "learner@robot=pqn", "robot.pqn_lambda=0.8")
    assert type(cfg.robot) is PQNConfig and cfg.robot.pqn_lambda == 0.8 and type(cfg.sensors) is DQNConfig
    for override, key in (("robot.pqn_lambda=1.5", "robot.pqn_lambda"), ("robot.prioritized=true", "robot.prioritized"),
                          ("robot.n_steps=3", "robot.n_steps")):
        with pytest.raises(ValueError, match=key):
            compose_cfg("+experiment=oc_muling", "budget=smoke", "learner@robot=pqn", override)
    with pytest.raises(ValueError, match="sensors.algorithm"):
        compose_cfg("+experiment=cjcc_muling", "budget=smoke", "learner@sensors=pqn")
    assert config_class_of(["lr", "width"]) is DQNConfig and config_class_of(["pqn_epochs", "lr"]) is PQNConfig


@pytest.mark.slow
def test_a_pqn_run_trains_and_its_config_reloads_as_pqns(tmp_path):
    from cppomdp_rl.training.load import load_run
    from cppomdp_rl.training.run import load_run_config, run_experiment

    cfg = compose_cfg("+experiment=oc_muling", "budget=smoke", "learner@robot=pqn", "progress=false", "figures=false")
    result = run_experiment(cfg, tmp_path / "run")
    assert result["phases"][0]["grad_steps"] > 0
    saved = load_run_config(tmp_path / "run")
    assert type(saved.robot) is PQNConfig and saved.robot == cfg.robot
    load_run(tmp_path / "run")  # its greedy policy loads for evaluation
