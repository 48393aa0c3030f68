"""The sensor group's centralised learners (VDN, QMIX) and the difference credit.

- the mixers and the team state on hand-made utilities and observations;
- the mixing learner's loss against the TD error written out by hand;
- the difference reward against a direct slot-by-slot re-simulation of every transmitting buoy's
  window with that buoy silent;
- a two-buoy toy where independent learners on SPEC's window reward fall silent and the mixing
  learners and the difference credit find the collision-free schedule; when both buoys hold the
  block, QMIX's monotonic value picks one fixed sender, and falls silent once collisions outweigh it.
"""

from __future__ import annotations

import hashlib
import json

import pytest
import torch
from tensordict import TensorDict
from torchrl.objectives.multiagent import QMixerLoss

from cppomdp_rl import CPPOMDPEnv
from cppomdp_rl.config import TrainConfig
from cppomdp_rl.config.keys import RETIRED, TRAJECTORY_FREE, flatten
from cppomdp_rl.envs.collision_game import CollisionGame
from cppomdp_rl.training.collision_game import train_on_game
from cppomdp_rl.envs.config import EnvConfig
from cppomdp_rl.envs.sensor_decision_env import SensorDecisionEnv
from cppomdp_rl.learners import greedy_policy, make_learner
from cppomdp_rl.learners.dqn import DQNConfig
from cppomdp_rl.learners.mixers import mixer_network
from cppomdp_rl.training.trainer import LATER_DEFAULTS, run_identity

from _helpers import STATE_ATTRS, scenario_state


# ----------------------------------------------------------------------------- mixers
def test_vdn_sums_hand_made_utilities():
    vdn = mixer_network("vdn", n_agents=3, aoi_max=10, N=12, embed_dim=8, device="cpu")
    q = torch.tensor([[1.0, -2.0, 0.5], [0.0, 0.0, 4.0]])[..., None]
    td = TensorDict({("sensors", "chosen_action_value"): q}, batch_size=[2])
    assert torch.equal(vdn(td).get(("team", "chosen_action_value")), torch.tensor([[-0.5], [4.0]]))


def test_qmix_is_monotonic_and_reads_the_true_map():
    torch.manual_seed(0)
    G, N = 9, 12
    qmix = mixer_network("qmix", n_agents=G, aoi_max=10, N=N, embed_dim=8, device="cpu")
    env = CPPOMDPEnv(EnvConfig(task="muling", channel="distributed"), num_envs=5, seed=2)
    obs = env.reset().get(("sensors", "observation"))
    # The team state: the robot's four channels and the union of the buoys' views, the true map.
    state = qmix.module
    seen = []
    state.mixer.forward = lambda q, s: seen.append(s) or q.sum(-2)
    q = torch.randn(5, G, 1)
    qmix(TensorDict({("sensors", "chosen_action_value"): q, ("sensors", "observation"): obs}, batch_size=[5]))
    s = seen[0].view(5, 5, N, N) / state.scale
    assert torch.allclose(s[:, :4], obs[:, 0, :4].float(), atol=1e-4)
    assert torch.allclose(s[:, 4].flatten(1), env.map.float(), atol=1e-4)
    del state.mixer.forward
    # Monotonic in every buoy's utility, whatever the state.
    q = torch.randn(5, G, 1, requires_grad=True)
    out = qmix(TensorDict({("sensors", "chosen_action_value"): q, ("sensors", "observation"): obs}, batch_size=[5]))
    out.get(("team", "chosen_action_value")).sum().backward()
    assert bool((q.grad >= 0).all()) and bool((q.grad > 0).any())


def test_vdn_loss_is_the_team_td_error():
    cfg = EnvConfig(task="debris", channel="distributed")
    torch.manual_seed(1)
    learner = make_learner("sensors", DQNConfig(network="mlp", learner="vdn", gamma=0.9), cfg)
    assert learner.mixes and isinstance(learner.loss, QMixerLoss)
    env = CPPOMDPEnv(cfg, num_envs=6, seed=0)
    obs = env.reset().get(("sensors", "observation"))
    nxt_obs = obs.roll(1, 0)
    action = torch.randint(2, (6, cfg.n_sensors))
    reward = torch.randn(6, 1)
    terminated = torch.tensor([True, False, False, True, False, False])[:, None]
    td = TensorDict({("sensors", "observation"): obs, ("sensors", "action"): action,
                     ("next", "sensors", "observation"): nxt_obs, ("next", "team", "reward"): reward,
                     ("next", "done"): terminated, ("next", "terminated"): terminated}, batch_size=[6])
    loss = learner.loss(td)["loss"]
    net = learner.greedy[0].module  # the buoys' Q-network; target = online at the start
    with torch.no_grad():
        q = net(obs).gather(-1, action[..., None]).squeeze(-1).sum(-1)
        target = reward.squeeze(-1) + 0.9 * (~terminated.squeeze(-1)) * net(nxt_obs).amax(-1).sum(-1)
    torch.testing.assert_close(loss, ((q - target) ** 2).mean(), rtol=1e-5, atol=1e-5)


def test_mixing_keys_are_checked():
    with pytest.raises(ValueError, match="robot.learner='vdn' is invalid: one robot has nothing to mix"):
        make_learner("robot", DQNConfig(learner="vdn"), EnvConfig())  # a team of robots may (test_team_env.py)
    with pytest.raises(ValueError, match="robot.learner"):
        DQNConfig(learner="coma").validate("robot")
    with pytest.raises(ValueError, match="sensors.learner"):
        DQNConfig(learner="coma").validate("sensors")
    with pytest.raises(ValueError, match="sensors.credit"):
        DQNConfig(learner="qmix", credit="difference").validate("sensors")
    with pytest.raises(ValueError, match="sensors.double_dqn"):
        DQNConfig(learner="vdn", double_dqn=True).validate("sensors")
    robot = greedy_policy("robot", DQNConfig(network="mlp"), EnvConfig(channel="centralized"))
    with pytest.raises(ValueError, match="sensors.credit='difference' needs"):
        SensorDecisionEnv(CPPOMDPEnv(EnvConfig(channel="centralized"), num_envs=2), robot, credit="difference")


# ----------------------------------------------------------------------------- difference credit
def restore(env: CPPOMDPEnv, state: dict) -> None:
    """Sets a full env from the test helpers' snapshot (an implementation apart from env.restore)."""
    for name in ("pos", "vessel", "k", "map", "terminated", "truncated", "window_collided", "ep_return", "ep_tx",
                 "ep_coll", "ep_deliv"):
        setattr(env, name, state[name].clone())
    env.obs = state["obs"].clone()
    for name in ("openings", "walls") if env.cfg.task == "debris" else ("targets", "active"):
        setattr(env.scenario, name, state[name].clone())


@pytest.mark.parametrize("task", ["debris", "muling"])
def test_difference_reward_equals_a_direct_resimulation(task):
    B, eta = 24, 0.6
    cfg = EnvConfig(task=task, channel="distributed", eta=eta)
    G, K_p = cfg.n_sensors, cfg.K_p
    torch.manual_seed(3)
    robot = greedy_policy("robot", DQNConfig(network="mlp"), cfg)  # deterministic given the observation
    sde = SensorDecisionEnv(CPPOMDPEnv(cfg, num_envs=B, seed=4), robot, credit="difference")
    twin = CPPOMDPEnv(cfg, num_envs=B, seed=99, backend="torch")
    td = sde.reset()
    g = torch.Generator().manual_seed(5)
    checked = {"alone": 0, "collided": 0, "silent": 0, "nonzero": 0}
    for _ in range(8):
        inner = sde.env
        start = {a: getattr(inner, a).clone() for a in STATE_ATTRS if a not in ("belief", "aoi")}
        start["obs"] = inner.obs.clone()
        start.update(scenario_state(inner))
        live = ~inner.done.clone()
        action = (torch.rand(B, G, generator=g) < 0.2).long()
        action[0] = 0
        action[0, :2] = 1  # grid 0: a collision of two buoys
        nxt = sde.step(td.set(("sensors", "action"), action)).get("next")
        team = nxt.get(("team", "reward")).squeeze(-1)
        reward = nxt.get(("sensors", "reward")).squeeze(-1)

        def window(a: torch.Tensor) -> torch.Tensor:  # the team reward of the window from `start`
            restore(twin, start)
            ttd = twin._wrap().set(("sensors", "action"), a)
            total = torch.zeros(B)
            for _ in range(K_p):
                robot(ttd)
                ttd = twin.step(ttd).get("next").set(("sensors", "action"), a)
                total += ttd.get(("robot", "reward")).squeeze(-1)
            talking = (a == 1) & live[:, None]
            n_tx = talking.sum(-1)
            return total - eta * torch.where(n_tx >= 2, n_tx, 0)

        torch.testing.assert_close(team, window(action), rtol=0, atol=1e-5)
        for b, gb in ((action == 1) & live[:, None]).nonzero().tolist():
            silent = action.clone()
            silent[b, gb] = 0
            torch.testing.assert_close(reward[b, gb], team[b] - window(silent)[b], rtol=0, atol=1e-5)
            checked["collided" if action[b].sum() >= 2 else "alone"] += 1
            checked["nonzero"] += int(abs(float(reward[b, gb])) > 1e-6)
        quiet = ~((action == 1) & live[:, None])
        assert bool((reward[quiet] == 0).all())
        checked["silent"] += int(quiet.sum())
        td = nxt
    assert min(checked.values()) > 0, checked


# ----------------------------------------------------------------------------- two-buoy toy
# The one-slot collision game (envs/collision_game.py), base 10, value 1. Own holders, η = 0.5:
# under ε-greedy exploration (ε = 0.4: the other buoy transmits 20 % of the time) SPEC's window
# reward makes transmitting the valuable block a loss (a collider forfeits the base:
# 0.8·11 − 0.2·0.5 < 10), while the team reward and the difference credit see only the stakes
# (0.8·1 − 0.2·1 > 0): the holder transmits, the other is silent.
TOY = CollisionGame(n_buoys=2, holders="own", eta=0.5)


def delivered(learner_kind: str, credit: str) -> float:
    """The share of test states where the greedy buoys deliver the valuable block without collision."""
    return train_on_game(TOY, learner_kind, credit, seed=0)["delivered"]


@pytest.mark.parametrize("learner_kind,credit", [("vdn", "window"), ("qmix", "window"), ("independent", "difference")])
def test_toy_team_learners_find_the_collision_free_schedule(learner_kind, credit):
    assert delivered(learner_kind, credit) >= 0.95


def test_toy_independent_learners_fall_silent():
    assert delivered("independent", "window") <= 0.05  # the mixer switched off


def test_qmix_picks_one_sender_when_both_hold_the_block_unless_collisions_outweigh_it():
    """Both buoys hold the block: "transmit only if the other is silent". QMIX breaks the symmetry
    into one fixed sender while a transmission pays under the partner's exploration ((1 − 2p)·value
    > 2p·η, p = 0.2: η < 1.5); at η = 2 the monotonic value learns silence."""
    out = train_on_game(CollisionGame(n_buoys=2, holders="shared", eta=0.5), "qmix", "window", seed=0)
    assert out["delivered"] >= 0.95 and sorted(out["sender_share"]) == [0.0, 1.0], out
    out = train_on_game(CollisionGame(n_buoys=2, holders="shared", eta=2.0), "qmix", "window", seed=0)
    assert out["silent"] >= 0.95, out


def test_mixing_learner_state_round_trips_and_sets_the_run_identity():
    torch.manual_seed(0)
    cfg = DQNConfig(network="mlp", learner="qmix")
    a, b = make_learner("sensors", cfg, TOY.env_cfg), make_learner("sensors", cfg, TOY.env_cfg)
    batch = TOY.transitions(a, "window", 32, torch.Generator().manual_seed(0))[0].reshape(-1)
    assert not torch.allclose(a.loss(batch)["loss"], b.loss(batch)["loss"])
    b.load_state_dict(a.state_dict())
    torch.testing.assert_close(a.loss(batch)["loss"], b.loss(batch)["loss"], rtol=0, atol=0)
    # The new keys at their defaults leave a run's identity (and its old checkpoints) as they were.
    base = TrainConfig()
    assert set(LATER_DEFAULTS) >= {"sensors.learner", "sensors.credit", "sensors.mixing_embed_dim"}
    mixed = TrainConfig()
    mixed.sensors.learner = "vdn"
    assert run_identity(base) != run_identity(mixed)
    old = {k: v for k, v in flatten(base).items() if k not in TRAJECTORY_FREE and not k.startswith("env.link.")
           and k not in LATER_DEFAULTS}
    old.update(RETIRED)  # (the identity hashed study.summary, None outside a summarised study, while TrainConfig held it)
    assert run_identity(base)["config_sha256"] == hashlib.sha256(json.dumps(old, sort_keys=True, default=str).encode()).hexdigest()
