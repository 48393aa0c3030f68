"""A sensor learner trained on the one-slot collision game (envs/collision_game.py)."""

from __future__ import annotations

from typing import Optional

import torch

from ..envs.collision_game import CollisionGame
from ..learners import make_learner
from ..learners.dqn import DQNConfig


def train_on_game(game: CollisionGame, learner_kind: str, credit: str, seed: int, batches: int = 150,
                  eps: float = 0.4, explore_probs: Optional[list[float]] = None, test_states: int = 1000) -> dict:
    """Train a sensor learner on `batches` batches of 64 one-slot episodes (4 gradient steps each,
    fixed ε) and read its greedy schedule on fresh states."""
    torch.manual_seed(seed)
    cfg = DQNConfig(network="mlp", learner=learner_kind, credit=credit, lr=3e-3, batch_size=64, warmup=256,
                    updates_per_batch=4, buffer_size=4096, eps_init=eps, eps_end=eps, gamma=0.0,
                    explore_probs=explore_probs)
    learner = make_learner("sensors", cfg, game.env_cfg)
    g = torch.Generator().manual_seed(seed)
    for _ in range(batches):
        learner.add(game.transitions(learner, credit, 64, g)[0])
        learner.update()
    return game.greedy_outcome(learner, test_states, g)


__all__ = ["train_on_game"]
