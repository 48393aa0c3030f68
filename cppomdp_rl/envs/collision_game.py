"""A one-slot collision game: the DJCC channel without the robot, for the sensor group's learners.

G buoys choose at once to stay silent (0) or transmit (1). The robot's reward for the slot is
`base`, plus `value` when exactly one transmitter holds the valuable block; two or more
transmitters collide, deliver nothing and pay η each. Who holds the block:

- `holders="own"`: one buoy per state, drawn at random, and it sees that it does. The best schedule
  follows the information (the holder sends, the others are silent), and each buoy can tell from
  its own observation: any factorisation expresses it.
- `holders="shared"`: every buoy holds it. The best schedule picks one sender, "transmit only if
  the others stay silent": a buoy's best action depends on the others', which a sum (VDN) or a
  monotonic mixer (QMIX) can only express by breaking the symmetry into one fixed sender.

Rewards per credit as in the env (envs/sensor_decision_env.py): `window` (SPEC's per-buoy reward:
a collider gets −η, every other buoy the robot's reward), `difference` (the team's reward less the
same slot with that buoy silent, for transmitters; 0 for silent buoys), and the team reward
("team", "reward") = robot's reward − η·|colliders| that VDN and QMIX learn from. Written by hand
because no library ships this game for TorchRL's multi-agent tensordicts; the learners are the
project's own, trained exactly as in a sensor phase (training/collision_game.py: train_on_game).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import torch
from tensordict import TensorDict

HOLDERS = ("own", "shared")


@dataclass(frozen=True)
class CollisionGame:
    n_buoys: int = 2
    holders: str = "own"
    base: float = 10.0
    value: float = 1.0
    eta: float = 0.5

    def __post_init__(self):
        if self.holders not in HOLDERS:
            raise ValueError(f"holders={self.holders!r}: choose one of {HOLDERS}")
        if self.n_buoys < 2:
            raise ValueError(f"n_buoys={self.n_buoys}: a collision needs at least 2 buoys")

    @property
    def env_cfg(self) -> SimpleNamespace:
        """What `make_learner` reads of an EnvConfig: G buoys with two actions and a 2×2 view."""
        return SimpleNamespace(n_sensors=self.n_buoys, sensor_actions=2, aoi_max=1, N=2, block=1)

    def draw(self, B: int, g: torch.Generator) -> tuple[torch.Tensor, torch.Tensor]:
        """(observations [B, G, 5, 2, 2] uint8, holder mask [B, G]): a holder's fifth channel reads 3."""
        G = self.n_buoys
        if self.holders == "own":
            holder = torch.nn.functional.one_hot(torch.randint(G, (B,), generator=g), G).bool()
        else:
            holder = torch.ones(B, G, dtype=torch.bool)
        obs = torch.ones(B, G, 5, 2, 2, dtype=torch.uint8)
        obs[..., 4, 0, 0] = torch.where(holder, 3, 1).to(torch.uint8)
        return obs, holder

    @staticmethod
    def delivered(action: torch.Tensor, holder: torch.Tensor) -> torch.Tensor:
        """[B] bool: exactly one transmitter, and it holds the block."""
        return (action.sum(-1) == 1) & ((action * holder).sum(-1) == 1)

    def team_reward(self, action: torch.Tensor, holder: torch.Tensor) -> torch.Tensor:
        n_tx = action.sum(-1)
        return self.base + self.value * self.delivered(action, holder) - self.eta * torch.where(n_tx >= 2, n_tx, 0)

    def buoy_rewards(self, action: torch.Tensor, holder: torch.Tensor, credit: str) -> torch.Tensor:
        team = self.team_reward(action, holder)
        if credit == "window":
            collided = (action == 1) & (action.sum(-1, keepdim=True) >= 2)
            return torch.where(collided, -self.eta, team[:, None] + self.eta * collided.sum(-1, keepdim=True))
        if credit == "difference":
            silent_one = torch.stack([self.team_reward(action.index_fill(1, torch.tensor([i]), 0), holder)
                                      for i in range(self.n_buoys)], -1)  # G one-slot re-plays, not a loop over envs
            return (team[:, None] - silent_one) * action
        raise ValueError(f"credit={credit!r}: choose window or difference")

    def transitions(self, learner, credit: str, B: int, g: torch.Generator) -> tuple[TensorDict, torch.Tensor]:
        """B one-slot episodes with the learner's exploring actions, as a sensor phase stores them."""
        obs, holder = self.draw(B, g)
        action = learner.explore(TensorDict({("sensors", "observation"): obs}, batch_size=[B])).get(("sensors", "action"))
        done = torch.ones(B, 1, 1, dtype=torch.bool)
        td = TensorDict({
            ("sensors", "observation"): obs[:, None], ("sensors", "action"): action[:, None],
            ("next", "sensors", "observation"): obs[:, None],
            ("next", "sensors", "reward"): self.buoy_rewards(action, holder, credit)[:, None, :, None],
            ("next", "team", "reward"): self.team_reward(action, holder)[:, None, None],
            ("next", "done"): done, ("next", "terminated"): done,
        }, batch_size=[B, 1])
        return td, holder

    @torch.no_grad()
    def greedy_outcome(self, learner, B: int, g: torch.Generator) -> dict:
        """Shares of B fresh states where the greedy buoys deliver the block alone, collide, or are all silent."""
        obs, holder = self.draw(B, g)
        action = learner.greedy(TensorDict({("sensors", "observation"): obs}, batch_size=[B])).get(("sensors", "action"))
        n_tx = action.sum(-1)
        senders = action.float().mean(0)
        return {"delivered": float(self.delivered(action, holder).float().mean()),
                "collided": float((n_tx >= 2).float().mean()),
                "silent": float((n_tx == 0).float().mean()), "sender_share": [round(float(s), 4) for s in senders]}


__all__ = ["CollisionGame", "HOLDERS"]
