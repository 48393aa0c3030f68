"""Centralised training of the sensor group (or of a team of robots, `robot.learner` with
env.n_robots > 1, the same way on the robots' summed reward): VDN and QMIX from TorchRL's mixers
and QMixerLoss.

Each buoy keeps its own Q-network and acts on its own observation (decentralised execution: the
greedy policy is the same `SensorQNet` + `QValueModule` as the independent learner's, and a
trained policy loads into either). Training instead fits a joint value to the team reward of the
window, ("team", "reward") = R − η·|colliders| (envs/sensor_decision_env.py):

- `vdn`: Q_tot = Σ_g Q_g(o_g, a_g) (TorchRL's `VDNMixer`);
- `qmix`: Q_tot = f_s(Q_1, ..., Q_G), monotonic in every Q_g, with f's weights made by
  hypernetworks from the global state s (TorchRL's `QMixer`). Here s is what no buoy sees alone:
  the robot's four channels and the true map, the union of the buoys' nine views.

Both bootstrap from the target networks' own greedy joint action (`QMixerLoss`: no double DQN).
"""

from __future__ import annotations

import torch
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.modules.models.multiagent import QMixer, VDNMixer
from torchrl.objectives import ValueEstimators
from torchrl.objectives.multiagent import QMixerLoss

from .networks import channel_scales

MIXERS = ("vdn", "qmix")


class WithTeamState(nn.Module):
    """QMIX's mixer fed with the global state built from the buoys' stacked observations.

    [*, G, 5, N, N] uint8 → state [*, 5·N·N] in [0, 1]: buoy 0's first four channels (the robot's
    observation, the same for every buoy) and, as the fifth, the elementwise max of the buoys' own
    views (UNKNOWN = 0 outside each view, so the max is the true map). Written here because TorchRL's
    QMixer takes a ready state tensor and the env has no global-state key.
    """

    def __init__(self, mixer: QMixer, aoi_max: int):
        super().__init__()
        self.mixer = mixer
        self.register_buffer("scale", torch.tensor(channel_scales(5, aoi_max))[:, None, None])

    def forward(self, chosen_action_value: torch.Tensor, obs: torch.Tensor) -> torch.Tensor:
        state = torch.cat([obs[..., 0, :4, :, :], obs[..., 4, :, :].amax(-3, keepdim=True)], -3)
        return self.mixer(chosen_action_value, (state.float() * self.scale).flatten(-3))


class WithRobotsState(nn.Module):
    """QMIX's mixer for a team of robots: the state is every robot's observation, [*, L, 4, N, N]
    uint8 → [*, L·4·N·N] in [0, 1] (what no robot sees alone: its teammates' beliefs)."""

    def __init__(self, mixer: QMixer, aoi_max: int):
        super().__init__()
        self.mixer = mixer
        self.register_buffer("scale", torch.tensor(channel_scales(4, aoi_max))[:, None, None])

    def forward(self, chosen_action_value: torch.Tensor, obs: torch.Tensor) -> torch.Tensor:
        return self.mixer(chosen_action_value, (obs.float() * self.scale).flatten(-4))


def mixer_network(kind: str, n_agents: int, aoi_max: int, N: int, embed_dim: int, device,
                  group: str = "sensors") -> TensorDictModule:
    """The mixer as a TensorDictModule: the group's chosen Q-values → ("team", "chosen_action_value")."""
    local, out = (group, "chosen_action_value"), [("team", "chosen_action_value")]
    if kind == "vdn":
        return TensorDictModule(VDNMixer(n_agents=n_agents, device=device), in_keys=[local], out_keys=out)
    if kind == "qmix":
        state, wrap = ((5 * N * N,), WithTeamState) if group == "sensors" else ((n_agents * 4 * N * N,), WithRobotsState)
        mixer = QMixer(state_shape=state, mixing_embed_dim=embed_dim, n_agents=n_agents, device=device)
        return TensorDictModule(wrap(mixer, aoi_max).to(device), in_keys=[local, (group, "observation")],
                                out_keys=out)
    raise ValueError(f"{group}.learner={kind!r} has no mixer: choose one of {MIXERS}")


def mixing_loss(greedy, cfg, keys: dict, env_cfg, device) -> QMixerLoss:
    """TorchRL's QMixerLoss over the buoys' greedy networks and a `sensors.learner` mixer, on the
    window's team reward ("team", "reward") and the env's own done flags. Only the loss and the reward
    it learns from differ from the independent learner's (learners/dqn.py): exploration, target
    updates, the optimizer (over the buoys' networks and the mixer together), the replay buffer and
    the checkpoint state are the same."""
    group = keys["observation"][0]
    n_agents = env_cfg.n_sensors if group == "sensors" else env_cfg.n_robots
    mixer = mixer_network(cfg.learner, n_agents, env_cfg.aoi_max, env_cfg.N, cfg.mixing_embed_dim, device, group)
    loss = QMixerLoss(greedy, mixer, action_space="categorical", delay_value=True, loss_function=cfg.loss_function)
    loss.set_keys(action_value=keys["action_value"], action=keys["action"], local_value=keys["chosen_action_value"],
                  global_value=("team", "chosen_action_value"), reward=("team", "reward"),
                  done="done", terminated="terminated")
    loss.make_value_estimator(ValueEstimators.TD0, gamma=cfg.gamma)
    return loss


def mixing_params(loss: QMixerLoss) -> list[torch.Tensor]:
    """The trained parameters of a mixing loss: the buoys' networks and the mixer."""
    return [*loss.local_value_network_params.values(True, True), *loss.mixer_network_params.values(True, True)]


__all__ = ["MIXERS", "WithRobotsState", "WithTeamState", "mixer_network", "mixing_loss", "mixing_params"]
