"""Senders that need no learning: TensorDict modules writing ("sensors", "action").

They read only what a sensor observes (its observation, and the slot index for schedules), so a
learned sender and a heuristic one are interchangeable in a policy. A `BlockChooser` picks one
block per grid; on the distributed channel that choice becomes "only buoy g transmits", a perfectly
coordinated schedule, so every centralized heuristic also runs on DJCC without collisions.
"""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModuleBase

from ..envs.channels import CHANNELS
from ..envs.config import EnvConfig
from ..envs.grid import Grid

OBS, ACTION, SLOT = ("sensors", "observation"), ("sensors", "action"), "slot"


class Sender(TensorDictModuleBase):
    in_keys = [OBS, SLOT]
    out_keys = [ACTION]

    def __init__(self, cfg: EnvConfig, seed: int = 0):
        super().__init__()
        self.cfg = cfg
        self.generator: torch.Generator | None = None
        self.seed = seed

    def rng(self, device: torch.device) -> torch.Generator:
        if self.generator is None or self.generator.device != device:
            self.generator = torch.Generator(device=device)
            self.generator.manual_seed(self.seed)
        return self.generator

    def act(self, obs: torch.Tensor, slot: torch.Tensor) -> torch.Tensor:
        """[B, G] long actions from observations [B, G, 5, N, N] and slots [B, 1]."""
        raise NotImplementedError

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        obs = tensordict.get(OBS)
        tensordict.set(ACTION, self.act(obs, tensordict.get(SLOT)))
        return tensordict


class BlockChooser(Sender):
    """Chooses one block per grid; formats it for the configured channel."""

    def __init__(self, cfg: EnvConfig, seed: int = 0):
        super().__init__(cfg, seed)
        if CHANNELS[cfg.channel].whole_map:
            raise ValueError(f"strategy sender needs a bandwidth-limited channel, got env.channel={cfg.channel!r}")
        self._grid = None

    def grid(self, device) -> Grid:
        if self._grid is None or self._grid.device != device:
            self._grid = Grid(self.cfg.N, self.cfg.blocks_per_side, self.cfg.v_l, device)
        return self._grid

    def choose(self, robot_obs: torch.Tensor, slot: torch.Tensor) -> torch.Tensor:
        """[B] block index from the robot's 4 channels [B, 4, N, N]."""
        raise NotImplementedError

    def act(self, obs, slot):
        block = self.choose(obs[:, 0, :4], slot.reshape(-1))
        if CHANNELS[self.cfg.channel].action_is_block:
            return block[:, None]
        return torch.nn.functional.one_hot(block, self.cfg.G)  # the chosen buoy alone transmits


def robot_xy(robot_obs: torch.Tensor, label: int | torch.Tensor = 1) -> torch.Tensor:
    """[B, 2] (x, y) of the robot whose cell holds `label` (an int or [B]) in the position channel:
    1 for the one robot; with several (TeamEnv's sensor observation) robot l holds l + 1."""
    B, N = robot_obs.shape[0], robot_obs.shape[-1]
    label = torch.as_tensor(label, device=robot_obs.device).reshape(-1, 1)
    cell = (robot_obs[:, 2].reshape(B, -1) == label).to(torch.uint8).argmax(-1)
    return torch.stack([cell % N, cell // N], -1)


class CommSlotsOnly(TensorDictModuleBase):
    """Runs a sender only on the grids at a communication slot.

    Elsewhere the env ignores the sensors' action, so a learned sender's networks need not run:
    a K_p-fold saving on acting (9 networks per grid in DJCC). Other grids get action 0.
    """

    in_keys = [OBS, SLOT, ("sensors", "comm_slot")]
    out_keys = [ACTION]

    def __init__(self, sender: TensorDictModuleBase):
        super().__init__()
        self.sender = sender

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        obs = tensordict.get(OBS)
        action = torch.zeros(obs.shape[:2], dtype=torch.long, device=obs.device)
        rows = tensordict.get(("sensors", "comm_slot"))[:, 0, 0].nonzero().squeeze(-1)
        if rows.numel():
            action[rows] = self.sender(tensordict.select(OBS, SLOT)[rows]).get(ACTION)
        tensordict.set(ACTION, action)
        return tensordict
