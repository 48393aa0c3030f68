"""The robot learner's sample-efficiency options (learners/dqn.py, networks.py), each on hand-made
data: prioritized replay samples by TD error and weights the loss; the dueling head is V + A − mean A;
LayerNorm makes the head blind to the trunk's scale; bad combinations are refused naming the key."""

import numpy as np
import pytest
import torch
from _pipeline import compose_cfg
from tensordict import TensorDict

from cppomdp_rl.envs import EnvConfig
from cppomdp_rl.learners.dqn import DQNConfig, DQNLearner
from cppomdp_rl.learners.networks import robot_qnet

ENV = EnvConfig(task="muling", channel="centralized").validate()


def transitions(B=64, big=8, seed=1):
    """B transitions; the first `big` pay reward 50 (a large TD error), the others 0."""
    g = torch.Generator().manual_seed(seed)
    reward = torch.zeros(B, 1)
    reward[:big] = 50.0
    return TensorDict({
        ("robot", "observation"): torch.randint(0, 4, (B, 4, 12, 12), dtype=torch.uint8, generator=g),
        ("robot", "action"): torch.randint(0, 4, (B,), generator=g),
        ("next", "robot", "observation"): torch.randint(0, 4, (B, 4, 12, 12), dtype=torch.uint8, generator=g),
        ("next", "robot", "reward"): reward,
        ("next", "robot", "done"): torch.zeros(B, 1, dtype=torch.bool),
        ("next", "robot", "terminated"): torch.zeros(B, 1, dtype=torch.bool),
    }, batch_size=[B])


def learner(**kw):
    torch.manual_seed(0)
    cfg = DQNConfig(width=8, batch_size=32, warmup=0, updates_per_batch=1, lr=1e-4, **kw)
    out = DQNLearner("robot", cfg, ENV)
    out.buffer.extend(transitions())
    return out


def share_of_big(l, draws=200):
    idx = torch.cat([l.buffer.sample()["index"] for _ in range(draws)])
    return (idx < 8).float().mean().item()


def test_prioritized_replay_samples_the_large_td_errors_more_often():
    uniform, per = learner(), learner(prioritized=True, priority_alpha=1.0)
    for _ in range(20):  # the loss writes |TD error|^α as each sample's priority
        uniform.update()
        per.update()
    torch.manual_seed(2)
    assert share_of_big(uniform) == pytest.approx(8 / 64, abs=0.03)
    torch.manual_seed(2)
    assert share_of_big(per) > 0.6  # 8 of 64 transitions hold nearly all of the TD error
    # and the priorities go into a checkpoint: a reloaded learner samples the same indices (the sampler
    # draws from numpy's global generator, which the trainer seeds at every chunk)
    again = learner(prioritized=True, priority_alpha=1.0)
    again.load_state_dict(per.state_dict())
    np.random.seed(4)
    a = per.buffer.sample()["index"]
    np.random.seed(4)
    assert torch.equal(again.buffer.sample()["index"], a)


def test_prioritized_loss_is_the_importance_weighted_mean():
    l = learner(prioritized=True)
    sample = transitions(B=6, big=3)
    weights = torch.tensor([0.1, 1.0, 0.5, 2.0, 0.0, 1.0])
    sample["priority_weight"] = weights
    loss = l.loss(sample.clone())["loss"]
    q = l.greedy[0].module(sample["robot", "observation"]).gather(-1, sample["robot", "action"][:, None]).squeeze(-1)
    with torch.no_grad():
        target_q = l.greedy[0].module(sample["next", "robot", "observation"])  # target = online at start
    y = sample["next", "robot", "reward"].squeeze(-1) + l.cfg.gamma * target_q.amax(-1)
    by_hand = (weights * (q - y) ** 2).sum() / weights.sum()
    assert float(loss) == pytest.approx(float(by_hand), rel=1e-5)
    assert float(loss) != pytest.approx(float(((q - y) ** 2).mean()), rel=1e-3)  # the weights matter


def test_the_dueling_head_is_value_plus_centred_advantage():
    torch.manual_seed(0)
    net = robot_qnet("tiled", 4, 100, width=8, dueling=True)
    x = torch.randint(0, 4, (16, 4, 12, 12), dtype=torch.uint8)
    head = net[-1]
    with torch.no_grad():
        q = net(x)
        features = net[1](net[0](x))
        assert torch.allclose(q.mean(-1), head.value(features).squeeze(-1), atol=1e-6)
        head.advantage[-1].bias += 3.0  # a constant advantage changes no Q-value
        assert torch.allclose(net(x), q, atol=1e-5)


@pytest.mark.parametrize("layer_norm", [False, True])
def test_layer_norm_makes_the_head_blind_to_the_trunks_scale(layer_norm):
    torch.manual_seed(0)
    net = robot_qnet("tiled", 4, 100, width=8, layer_norm=layer_norm)
    x = torch.randint(0, 4, (16, 4, 12, 12), dtype=torch.uint8)
    with torch.no_grad():
        last = [m for m in net[1] if isinstance(m, torch.nn.Conv2d)][-1]
        qs = []
        for _ in range(2):  # ReLU is positively homogeneous: each time the trunk's features scale by 10
            last.weight *= 10
            last.bias *= 10
            qs.append(net(x))  # (scaled up first, so that LayerNorm's eps is negligible beside them)
        change = float((qs[1] - qs[0]).abs().max() / qs[0].abs().max())
    assert (change < 1e-3) if layer_norm else (change > 0.5), change


def test_the_learning_rate_falls_linearly_to_lr_end_over_the_phase_and_a_reload_keeps_it():
    decaying, constant = learner(lr_end=1e-5), learner()
    lr = lambda l: [g["lr"] for g in l.optim.param_groups]  # noqa: E731
    for fraction, expected in ((0.0, 1e-4), (0.5, 5.5e-5), (1.0, 1e-5), (1.3, 1e-5)):
        decaying.set_progress(fraction)
        constant.set_progress(fraction)
        assert lr(decaying) == pytest.approx([expected]) and lr(constant) == [1e-4]
    decaying.set_progress(0.25)
    again = learner(lr_end=1e-5)
    again.load_state_dict(decaying.state_dict())
    assert lr(again) == pytest.approx([7.75e-5])  # a resumed run steps on with the same rate


def test_options_off_keep_the_papers_network_and_state_dict():
    torch.manual_seed(0)
    names = list(robot_qnet("tiled", 4, 100, width=8).state_dict())
    assert names == list(robot_qnet("tiled", 4, 100, width=8, dueling=False, layer_norm=False).state_dict())
    assert names != list(robot_qnet("tiled", 4, 100, width=8, dueling=True).state_dict())


@pytest.mark.parametrize("overrides, key", [
    (("sensors.dueling=true",), "sensors.dueling"),
    (("sensors.layer_norm=true",), "sensors.layer_norm"),
    (("robot.dueling=true", "robot.network=table1"), "robot.network"),
    (("robot.priority_alpha=1.5",), "robot.priority_alpha"),
    (("robot.lr_end=0.01",), "robot.lr_end"),  # above lr: a rise, not a decay
])
def test_bad_option_combinations_are_refused_naming_the_key(overrides, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        compose_cfg("+experiment=cjcc_debris", "budget=smoke", *overrides)


def test_prioritized_replay_is_refused_for_a_mixing_learner():
    with pytest.raises(ValueError, match=r"sensors\.prioritized"):
        compose_cfg("+experiment=djcc_debris", "budget=smoke", "sensors.learner=vdn", "sensors.prioritized=true")
