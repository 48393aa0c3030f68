"""PQN (Gallici et al. 2024, "Simplifying Deep Temporal Difference Learning"; CleanRL's pqn.py):
Q(λ) returns on each collector batch of many grids, no replay buffer and no target network.

Each batch ([grids, slots], the collector's) is learned from once: λ-returns computed backward
over its slots with the current network,

    G_t = r_t + γ (1 − term_t) [(1 − λ) max_a Q(o'_t, a) + λ G_{t+1}],

where the chain stops at an episode's end (its last slot bootstraps from its own o'), and at the
batch's last slot (G = r + γ max Q(o')); then `pqn_epochs` passes over the batch in
`pqn_minibatches` shuffled minibatches of the loss (Q(o_t, a_t) − G_t)². The Q-network, ε-greedy
exploration, Adam, gradient clipping and the checkpoints are the DQN learner's (dqn.py); PQN's
paper pairs it with LayerNorm (`robot.layer_norm=true`). Robot only: the sensors' decisions come
from a semi-MDP whose windows PQN's per-slot returns do not follow.

Select it with `learner@robot=pqn` (registered in the ConfigStore by config/schema.py); the keys
are DQN's plus `pqn_lambda`, `pqn_epochs`, `pqn_minibatches`. Written here because TorchRL ships no
PQN loss; its TD(λ) estimator needs a value network per step and does not take max over actions.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import torch
from tensordict import TensorDictBase

from .dqn import DQNConfig, DQNLearner


@dataclass
class PQNConfig(DQNConfig):
    algorithm: ClassVar[str] = "pqn"
    pqn_lambda: float = 0.65  # λ of the Q(λ) returns (CleanRL's default)
    pqn_epochs: int = 2  # passes over each collector batch
    pqn_minibatches: int = 4  # minibatches per pass

    @staticmethod
    def associated_class() -> type:
        return PQNLearner

    def validate(self, name: str, n_actions: int | None = None) -> "PQNConfig":
        super().validate(name, n_actions)

        def need(ok, key, allowed):
            if not ok:
                raise ValueError(f"{name}.{key}={getattr(self, key)!r} is invalid: must be {allowed}")

        from ..envs.checks import finite_in

        need(name == "robot", "algorithm", "the robot's only (PQN learns per slot; learner@robot=pqn)")
        need(finite_in(self.pqn_lambda, 0, 1), "pqn_lambda", "in [0, 1]")
        for key in ("pqn_epochs", "pqn_minibatches"):
            need(isinstance(getattr(self, key), int) and getattr(self, key) >= 1, key, "an integer >= 1")
        for key in ("prioritized", "double_dqn", "demo_planner", "atoms", "reset_every"):
            need(not getattr(self, key), key, "off with PQN (no replay buffer, no target network)")
        need(self.n_steps == 1, "n_steps", "1 with PQN (its λ-returns span the batch)")
        return self


def q_lambda_returns(reward: torch.Tensor, terminated: torch.Tensor, done: torch.Tensor, next_max: torch.Tensor,
                     gamma: float, lam: float) -> torch.Tensor:
    """[grids, slots] Q(λ) returns of a batch: `reward`, `terminated`, `done` and `next_max`
    (max_a Q(o'_t, a)) are [grids, slots]; the chain restarts after every done slot and the batch's
    last slot bootstraps fully."""
    G = torch.empty_like(reward)
    following = next_max[:, -1]
    for t in range(reward.shape[1] - 1, -1, -1):
        last = done[:, t] | (t == reward.shape[1] - 1)
        mixed = torch.where(last, next_max[:, t], (1 - lam) * next_max[:, t] + lam * following)
        G[:, t] = reward[:, t] + gamma * (~terminated[:, t]).float() * mixed
        following = G[:, t]
    return G


class PQNLearner(DQNLearner):
    """The `Learner` protocol with PQN's update: the DQN learner's networks and exploration, the
    collector's batch instead of a replay buffer."""

    def __init__(self, group, cfg, env_cfg, device="cpu", precision="fp32", compile=False, demo_capacity=0):
        if group != "robot":
            raise ValueError(f"{group}.algorithm='pqn' is invalid: PQN learns the robot only")
        super().__init__(group, cfg, env_cfg, device, precision, compile, demo_capacity)
        self._batch = None

    def add(self, batch: TensorDictBase) -> int:
        self._batch = batch  # [grids, slots]: learned from once, in `update`
        return batch.numel()

    def update(self) -> float | None:
        """`pqn_epochs` × `pqn_minibatches` gradient steps on the last batch's Q(λ) returns; the mean loss."""
        c, k, batch = self.cfg, self.keys, self._batch
        if batch is None:
            return None
        self._batch = None
        q_net = self.greedy[0]
        with torch.no_grad():  # max_a Q(o', a) with the network as it is before this batch's steps
            next_max = q_net(batch.get("next").select(k["observation"]).clone()).get(k["action_value"]).float().amax(-1)
        flags = {f: batch.get(("next", f)).squeeze(-1) for f in ("terminated", "done")}
        target = q_lambda_returns(batch.get(("next", "robot", "reward")).squeeze(-1), flags["terminated"], flags["done"],
                                  next_max, c.gamma, c.pqn_lambda).reshape(-1)
        rows_td = batch.select(k["observation"], k["action"]).reshape(-1)
        total, steps = 0.0, 0
        for _ in range(c.pqn_epochs):
            for rows in torch.randperm(rows_td.numel(), device=target.device).chunk(c.pqn_minibatches):
                part = rows_td[rows]
                q = q_net(part.select(k["observation"]).clone()).get(k["action_value"]).float()
                chosen = q.gather(-1, part.get(k["action"])[:, None]).squeeze(-1)
                loss = torch.nn.functional.mse_loss(chosen, target[rows])
                self._descend(loss, "PQN")
                self.grad_steps += 1
                total, steps = total + loss.item(), steps + 1
        return total / steps


__all__ = ["PQNConfig", "PQNLearner", "q_lambda_returns"]
