"""The acoustic link under a channel: what happens to a block the channel delivers.

`env.link.model`:
- `ideal` (the paper): every delivered block arrives;
- `erasure`: each delivered block is lost with probability `p`;
- `gilbert_elliott`: a two-state Markov chain per grid (good, bad) steps once per communication
  slot; a block delivered in state s is lost with probability `loss_good` / `loss_bad`. The chain
  starts each episode in its stationary state: bad with probability p_gb / (p_gb + p_bg).

`env.link.delay` = d: a block that is not lost arrives d slots after it was sent, showing the map of
the slot it was sent for, with AoI d on arrival; it replaces only cells the robot knows no more
recently (AoI >= d), and the robot's own field of view, sensed at the same slot, comes after it.
Deliveries in flight when an episode ends are dropped.

Rules beside the channel's own: in DJCC a collision is decided before the link, so a collided slot
delivers nothing whatever the link; the oracle channel (the whole map every slot, with no channel
bottleneck) takes only the ideal link. The model lives in the tensor step; the fused step
implements only `ideal` with d = 0 and refuses the rest (envs/fused/__init__.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

LINK_MODELS = ("ideal", "erasure", "gilbert_elliott")


def receive_late(belief: torch.Tensor, aoi: torch.Tensor, cells: torch.Tensor, values: torch.Tensor, age: int,
                 here: torch.Tensor) -> None:
    """A delayed block arrives, in place: the flat maps `belief` / `aoi` [..., N*N] show `values` at
    `cells` [..., m] (-1: none) with AoI `age` where their information is no more recent (AoI >= age).
    `here` [..., 1] (the robot's own cell, sensed afterwards anyway) stands in for the missing cells."""
    safe = torch.where(cells >= 0, cells, here)
    now_b, now_a = belief.gather(-1, safe), aoi.gather(-1, safe)
    newer = (cells >= 0) & (now_a >= age)
    belief.scatter_(-1, safe, torch.where(newer, values, now_b))
    aoi.scatter_(-1, safe, torch.where(newer, torch.full_like(now_a, age), now_a))


@dataclass
class LinkConfig:
    model: str = "ideal"
    p: float = 0.0  # erasure: loss probability of a delivered block
    p_gb: float = 0.0  # gilbert_elliott: P(good -> bad) per communication slot
    p_bg: float = 1.0  # gilbert_elliott: P(bad -> good) per communication slot
    loss_good: float = 0.0  # gilbert_elliott: loss probability in the good state
    loss_bad: float = 1.0  # gilbert_elliott: loss probability in the bad state
    delay: int = 0  # slots from a block's sending to its arrival

    @property
    def active(self) -> bool:
        """Anything but the paper's link: the step runs the link model (and draws its random numbers)."""
        return self.model != "ideal" or self.delay != 0

    @property
    def stationary_bad(self) -> float:
        return self.p_gb / (self.p_gb + self.p_bg) if self.model == "gilbert_elliott" else 0.0

    @property
    def mean_loss(self) -> float:
        """The long-run share of delivered blocks that are lost."""
        if self.model == "erasure":
            return self.p
        if self.model == "gilbert_elliott":
            return (1 - self.stationary_bad) * self.loss_good + self.stationary_bad * self.loss_bad
        return 0.0

    def validate(self, has_link: bool, K: int) -> None:
        """`has_link`: whether the channel above can carry a link (the oracle channel has none)."""
        from ..checks import finite_in

        def need(ok: bool, key: str, allowed: str) -> None:
            if not ok:
                raise ValueError(f"env.link.{key}={getattr(self, key)!r} is invalid: must be {allowed}")

        need(self.model in LINK_MODELS, "model", f"one of {LINK_MODELS}")
        for key in ("p", "p_gb", "p_bg", "loss_good", "loss_bad"):
            need(finite_in(getattr(self, key), 0, 1), key, "a probability in [0, 1]")
        if self.model == "gilbert_elliott":
            need(self.p_gb + self.p_bg > 0, "p_bg", "> 0 when p_gb = 0 (the chain needs a way between its states)")
        need(isinstance(self.delay, int) and not isinstance(self.delay, bool) and 0 <= self.delay <= K, "delay",
             f"an integer in [0, K={K}]")
        if not has_link:
            need(not self.active, "model", "'ideal' with delay 0 on the oracle channel (it has no link)")


class Link:
    """The link's state over B grids: the Gilbert-Elliott state and the deliveries in flight."""

    def __init__(self, cfg: LinkConfig, B: int, block_cells: int, device):
        self.cfg, self.B = cfg, B
        self.bad = torch.zeros(B, dtype=torch.bool, device=device)
        d, m = cfg.delay, block_cells
        self.queue_cells = torch.full((B, d, m), -1, dtype=torch.long, device=device)  # ring of d slots
        self.queue_values = torch.zeros(B, d, m, dtype=torch.uint8, device=device)
        self.head = 0

    def reset(self, rows: torch.Tensor, rng: torch.Generator) -> None:
        """New episodes on `rows`: nothing in flight; the GE chain drawn from its stationary law."""
        if self.cfg.model == "gilbert_elliott":
            u = torch.rand(rows.numel(), generator=rng, device=self.bad.device)
            self.bad[rows] = u < self.cfg.stationary_bad
        if self.cfg.delay:
            self.queue_cells[rows] = -1

    def transmit(self, cells: torch.Tensor, comm: torch.Tensor, true_map: torch.Tensor, rng: torch.Generator):
        """One slot of the link. `cells` [B, m] are what the channel delivered this slot (-1:
        nothing; a block, or with robots that send a robot's view), `true_map` the map they show.
        Returns (cells arriving now [B, m], their values or None to read them from the current map,
        their AoI, lost [B] bool, sent [B] bool)."""
        c = self.cfg
        sent = (cells >= 0).any(-1)
        lost = torch.zeros_like(sent)
        if c.model != "ideal":
            u = torch.rand(self.B, generator=rng, device=sent.device)
            if c.model == "erasure":
                lost = sent & (u < c.p)
            else:
                p_loss = torch.where(self.bad, c.loss_bad, c.loss_good)
                lost = sent & (u < p_loss)
                step = torch.rand(self.B, generator=rng, device=sent.device)
                self.bad = torch.where(comm, torch.where(self.bad, step >= c.p_bg, step < c.p_gb), self.bad)
        kept = torch.where(lost[:, None], -1, cells)
        if not c.delay:
            return kept, None, 0, lost, sent
        # The ring: the entry written d slots ago is due now; this slot's goes in its place.
        due_cells = self.queue_cells[:, self.head].clone()
        due_values = self.queue_values[:, self.head].clone()
        self.queue_cells[:, self.head] = kept
        self.queue_values[:, self.head] = true_map.gather(1, kept.clamp(min=0))
        self.head = (self.head + 1) % c.delay
        return due_cells, due_values, c.delay, lost, sent


__all__ = ["LinkConfig", "Link", "LINK_MODELS"]
