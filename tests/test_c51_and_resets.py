"""Two of the robot learner's sample-efficiency options (learners/dqn.py), on hand-made data:
distributional DQN (C51: `robot.atoms`) and periodic resets (`robot.reset_every`)."""

import math

import pytest
import torch
from _pipeline import compose_cfg
from tensordict import TensorDict
from test_learner_options import ENV, learner, share_of_big, transitions

from cppomdp_rl.learners.dqn import DQNConfig, DQNLearner, greedy_policy

C51 = dict(atoms=3, v_min=-1.0, v_max=1.0, double_dqn=True)  # the support {-1, 0, 1}


def set_distribution(l: DQNLearner, log_p: torch.Tensor) -> None:
    """Every observation's logits [atoms, actions] = `log_p`, in the online and the target network."""
    last = l.greedy[0].module[-2][-1]  # the head MLP's last Linear (before the Unflatten to [atoms, actions])
    with torch.no_grad():
        last.weight.zero_()
        last.bias.copy_(log_p.flatten())  # unflattened as [atoms, actions]
        for key, p in l.loss.value_network_params.items(True, True):
            l.loss.target_value_network_params.get(key).copy_(p)


def rows(reward, terminated):
    B = len(reward)
    g = torch.Generator().manual_seed(3)
    return TensorDict({
        ("robot", "observation"): torch.randint(0, 4, (B, 4, 12, 12), dtype=torch.uint8, generator=g),
        ("robot", "action"): torch.zeros(B, dtype=torch.long),
        ("next", "robot", "observation"): torch.randint(0, 4, (B, 4, 12, 12), dtype=torch.uint8, generator=g),
        ("next", "robot", "reward"): torch.tensor(reward).view(B, 1),
        ("next", "robot", "done"): torch.tensor(terminated).view(B, 1),
        ("next", "robot", "terminated"): torch.tensor(terminated).view(B, 1),
    }, batch_size=[B])


def test_c51_loss_is_the_cross_entropy_to_the_projected_target():
    l = learner(gamma=0.5, **C51)
    p = torch.tensor([1.0, 2.0, 3.0]) / 6  # every action's return distribution over {-1, 0, 1}
    set_distribution(l, p.log()[:, None].expand(3, 4))
    batch = rows([0.5, 0.0], [True, False])
    # A terminal reward of 0.5 falls between the atoms 0 and 1: half to each. Not terminal, reward 0,
    # γ = 0.5: the next distribution shrinks onto {-0.5, 0, 0.5} and splits back onto the atoms.
    m_terminal = torch.tensor([0.0, 0.5, 0.5])
    m_next = torch.tensor([p[0] / 2, p[0] / 2 + p[1] + p[2] / 2, p[2] / 2])
    by_hand = torch.stack([-(m_terminal * p.log()).sum(), -(m_next * p.log()).sum()])
    loss = l.loss(batch)["loss"].detach()
    assert float(loss) == pytest.approx(float(by_hand.mean()), rel=1e-5)
    assert batch["td_error"].squeeze(-1).tolist() == pytest.approx(by_hand.tolist(), rel=1e-5)  # the priorities


def test_c51_acts_on_the_expected_return_not_the_likeliest_atom():
    l = learner(**C51)
    p = torch.full((3, 4), 1e-9)
    p[1, 0] = 1.0  # action 0: return 0 for sure
    p[0, 1], p[2, 1] = 0.45, 0.55  # action 1: expected 0.1, though no atom is likelier than 0.55
    p[0, 2] = p[0, 3] = 1.0  # actions 2, 3: −1
    set_distribution(l, p.log())
    out = l.greedy(rows([0.0], [False]).select(("robot", "observation")))
    assert out["robot", "action"].tolist() == [1]
    assert out["robot", "action_value"].shape == (1, 3, 4)  # the log-probabilities


def test_c51_with_prioritized_replay_samples_the_large_errors_more_often():
    per, uniform = learner(prioritized=True, priority_alpha=1.0, **C51), learner(**C51)
    for l in (per, uniform):  # every return believed to be −1: 8 of the 64 transitions pay 50 (clipped to 1)
        set_distribution(l, torch.tensor([0.98, 0.01, 0.01]).log()[:, None].expand(3, 4))
        for _ in range(20):
            l.update()
    torch.manual_seed(2)
    assert share_of_big(uniform) == pytest.approx(8 / 64, abs=0.03)
    torch.manual_seed(2)
    assert share_of_big(per) > 0.5  # their cross-entropy, −log 0.01, is the buffer's largest


def test_a_c51_policy_reloads_greedy_alone():
    l = learner(**C51)
    obs = rows([0.0] * 5, [False] * 5).select(("robot", "observation"))
    again = greedy_policy("robot", l.cfg, ENV)
    again.load_state_dict(l.policy_state_dict())
    assert torch.equal(again(obs.clone())["robot", "action_value"], l.greedy(obs.clone())["robot", "action_value"])


@pytest.mark.parametrize("part", ["head", "all"])
def test_a_reset_redraws_the_part_blends_keep_and_syncs_the_target(part):
    l = learner(reset_every=1000, reset_part=part, reset_keep=0.25)
    for _ in range(3):
        l.update()  # Adam has moments, the target lags the online network
    net = l.greedy[0].module
    chosen = {id(p) for p in (net.parameters() if part == "all" else torch.nn.ModuleList(list(net)[2:]).parameters())}
    before = {k: p.detach().clone() for k, p in l.loss.value_network_params.items(True, True)}
    torch.manual_seed(7)
    fresh = TensorDict.from_module(greedy_policy("robot", l.cfg, ENV))
    torch.manual_seed(7)
    l.reset_weights()
    online, target = l.loss.value_network_params, l.loss.target_value_network_params
    n_reset = 0
    for key, p in online.items(True, True):
        if id(p) in chosen:
            n_reset += 1
            assert torch.allclose(p, 0.25 * before[key] + 0.75 * fresh.get(key), atol=1e-6), key
            assert torch.equal(target.get(key), p) and p not in l.optim.state, key
        else:
            assert torch.equal(p, before[key]), key
            assert not isinstance(p, torch.nn.Parameter) or (part == "head" and p in l.optim.state), key
    assert n_reset == len(chosen) and (part == "all" or n_reset < len(list(net.parameters())))


def test_resets_come_every_reset_every_gradient_steps(monkeypatch):
    l = learner(reset_every=3)
    calls = []
    monkeypatch.setattr(l, "reset_weights", lambda: calls.append(l.grad_steps))
    for _ in range(7):
        l.update()
    assert calls == [3, 6]


def test_before_its_first_reset_a_learner_trains_as_the_papers_dqn():
    plain, off = learner(), learner(reset_every=1000)  # no reset within 5 steps: nothing drawn, nothing changed
    for l in (plain, off):
        torch.manual_seed(5)  # the same minibatches
        for _ in range(5):
            l.update()
    assert all(torch.equal(a, b) for a, b in zip(plain.policy_state_dict().values(), off.policy_state_dict().values()))


@pytest.mark.parametrize("overrides, key", [
    (("robot.atoms=51",), "robot.double_dqn"),  # C51's loss is double DQN's
    (("robot.atoms=1", "robot.double_dqn=true"), "robot.atoms"),
    (("robot.atoms=51", "robot.double_dqn=true", "robot.v_min=5.0", "robot.v_max=5.0"), "robot.v_max"),
    (("robot.atoms=51", "robot.double_dqn=true", "robot.loss_function=smooth_l1"), "robot.loss_function"),
    (("sensors.atoms=51", "sensors.double_dqn=true"), "sensors.atoms"),
    (("robot.reset_every=100", "robot.network=table1"), "robot.reset_part"),
    (("robot.reset_every=100", "robot.reset_part=trunk"), "robot.reset_part"),
    (("robot.reset_keep=1.0",), "robot.reset_keep"),
    (("sensors.reset_every=10",), "sensors.reset_every"),
])
def test_bad_c51_and_reset_settings_are_refused_naming_the_key(overrides, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        compose_cfg("+experiment=cjcc_debris", "budget=smoke", *overrides)


@pytest.mark.parametrize("overrides, key", [
    (("robot.atoms=51", "robot.double_dqn=true"), "robot.atoms"),
    (("robot.reset_every=100",), "robot.reset_every"),
])
def test_c51_and_resets_are_refused_for_a_team(overrides, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        compose_cfg("+experiment=cc_muling_2robots", "budget=smoke", *overrides)


def test_the_default_support_holds_every_return_of_the_robots_reward():
    c, env = DQNConfig(), ENV
    low, high = -env.sigma / (1 - c.gamma), env.rho + env.sigma / (1 - c.gamma)
    assert c.v_min <= low and high <= c.v_max and not math.isclose(c.v_min, c.v_max)
