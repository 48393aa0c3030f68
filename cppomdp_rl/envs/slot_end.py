"""The end of a slot, the same for one robot (CPPOMDPEnv) and a team (TeamEnv): the sensors'
reward shares and the episode counters, from the channel's delivery and the robots' reward."""

from __future__ import annotations

import torch

from .channels.base import Delivery


def close_slot(env, d: Delivery, comm: torch.Tensor, live: torch.Tensor, reward: torch.Tensor,
               success: torch.Tensor) -> torch.Tensor:
    """Updates `env`'s window and episode state in place (new tensors, never written into ones an
    output may alias) and returns the sensors' reward [B, G]. `reward` [B] is the robots' reward
    this slot (a team's: its sum), `comm` and `live` [B] the communication slot and the live grids."""
    cfg = env.cfg
    # Each slot of a window carries the robots' reward, except for the colliders: -η at its first slot.
    env.window_collided = torch.where(comm[:, None], d.collided, env.window_collided)
    sensor_reward = torch.where(env.window_collided | ~live[:, None], 0.0, reward[:, None])
    sensor_reward = sensor_reward - cfg.eta * (d.collided & comm[:, None]).float()
    env.ep_return = env.ep_return + reward
    env.ep_tx = env.ep_tx + d.transmissions * comm
    env.ep_coll = env.ep_coll + (comm & (d.transmissions >= 2)).long()  # robots that send collide too
    env.ep_deliv = env.ep_deliv + (d.block >= 0).long()
    env.terminated = env.terminated | success
    env.truncated = env.truncated | (live & ~success & (env.k >= cfg.K))
    return sensor_reward


__all__ = ["close_slot"]
