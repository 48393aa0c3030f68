"""The sensors' view of the CP-POMDP: one step = one communication decision = K_p slots.

A sensor acts only at communication slots, so its transition runs from one communication slot to
the next. This wrapper steps the slot-level `CPPOMDPEnv` K_p times per call, with the given
(frozen) robot policy choosing the moves, and returns the sensors' next observation at the next
communication slot and their rewards for the window. TorchRL has no semi-MDP wrapper; this is that.

Rewards of a window (R: the robot's rewards summed over its K_p slots; C: the buoys that
transmitted into a collision at its communication slot):
- ("team", "reward") [B, 1]: R − η·|C|, what a mixing learner (VDN, QMIX) learns from;
- ("sensors", "reward") [B, G, 1], by `credit`:
  - "window" (SPEC): R for each buoy, or −η for a buoy in C;
  - "difference": the team reward minus the team reward of the same window with that buoy silent,
    0 for a buoy that stayed silent. The counterfactual window is re-simulated exactly, batched
    over the transmitting buoys of all grids: the same grids from the same slot, the same frozen
    robot, the other buoys' same actions. A window's rewards draw no random numbers (the map
    drifts only at its last slot, after its last reward), so "the same draws" holds trivially;
    the lossy links (env.link) would draw, and are refused.
"""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModuleBase
from torchrl.data import Composite, Unbounded
from torchrl.envs import EnvBase

from .channels import CHANNELS
from .cppomdp_env import CPPOMDPEnv

PASSED = ("episode", "slot")  # keys copied through from the slot-level env


CREDITS = ("window", "difference")


def credit_error(credit: str, cfg) -> str | None:
    """Why the sensor credit `credit` cannot run on the env config `cfg`; None when it can."""
    if credit not in CREDITS:
        return f"sensors.credit={credit!r} is invalid: choose one of {CREDITS}"
    if credit == "difference" and cfg.n_robots > 1:
        return f"sensors.credit='difference' replays one robot's grids: env.n_robots must be 1 (got {cfg.n_robots})"
    if credit == "difference" and (not CHANNELS[cfg.channel].collides or cfg.link.active):
        return ("sensors.credit='difference' needs buoys that can stay silent over the ideal link: "
                f"env.channel='distributed' and env.link.model='ideal' (got {cfg.channel!r}, {cfg.link.model!r})")
    return None


class SensorDecisionEnv(EnvBase):
    batch_locked = True

    def __init__(self, env: CPPOMDPEnv, robot_policy: TensorDictModuleBase, credit: str = "window"):
        error = credit_error(credit, env.cfg)
        if error:
            raise ValueError(error)
        super().__init__(batch_size=env.batch_size, device=env.device)
        self.env, self.robot_policy, self.credit = env, robot_policy, credit
        self.K_p = env.cfg.K_p
        self._replays: dict[int, CPPOMDPEnv] = {}  # counterfactual envs by size (difference credit)
        obs = env.full_observation_spec
        self.full_observation_spec = Composite(
            sensors=obs["sensors"].clone(), episode=obs["episode"].clone(), slot=obs["slot"].clone(),
            robot=obs["robot"].clone(), shape=env.batch_size,
        )
        self.full_action_spec = Composite(sensors=env.full_action_spec["sensors"].clone(), shape=env.batch_size)
        self.full_reward_spec = Composite(
            sensors=env.full_reward_spec["sensors"].clone(),
            team=Composite(reward=Unbounded(shape=(*env.batch_size, 1), device=env.device), shape=env.batch_size),
            shape=env.batch_size,
        )
        self.full_done_spec = env.full_done_spec.clone()
        self._inner: TensorDictBase | None = None
        self._slots = torch.zeros((), dtype=torch.long, device=env.device)  # live robot slots stepped

    @property
    def slots(self) -> int:
        return int(self._slots)

    def _set_seed(self, seed: int | None):
        self.env.set_seed(seed)

    def _outer(self, td: TensorDictBase) -> TensorDictBase:
        out = td.select("sensors", "robot", *PASSED, "done", "terminated", "truncated")
        out = out.exclude(("sensors", "action"), ("sensors", "reward"), ("robot", "action"), ("robot", "reward"))
        return out

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        self._inner = self.env.reset(tensordict.select("_reset") if tensordict is not None and "_reset" in tensordict.keys() else None)
        return self._outer(self._inner)

    @torch.no_grad()
    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        # Checked before the window's first slot touches anything (the slot counter, the inner td).
        key = ("sensors", "action")
        action = self.env.checked_action(key, tensordict.get(key, None))
        env = self.env
        if self.credit == "difference":  # the (grid, buoy) pairs transmitting, and their grids' state
            pairs = ((action == 1) & ~env.done[:, None]).nonzero()
            start, silent = self._counterfactuals(pairs, action) if pairs.numel() else (None, None)
        td = self._inner
        td.set(key, action)
        window = torch.zeros(env.B, env.G, 1, device=self.device)
        td, team = self._window(env, td, window, count_slots=True)
        self._inner = td
        out = self._outer(td)
        if self.credit == "difference":
            window = torch.zeros_like(window)
            if start is not None:
                cf = self._replay(start, silent)[: len(pairs)]
                window[pairs[:, 0], pairs[:, 1], 0] = team[pairs[:, 0]] - cf
        out.set(("sensors", "reward"), window)
        out.set(("team", "reward"), team[:, None])
        return out

    def _window(self, env: CPPOMDPEnv, td: TensorDictBase, window: torch.Tensor | None = None,
                count_slots: bool = False) -> tuple[TensorDictBase, torch.Tensor]:
        """Steps `env` through one window from a communication slot with the sensor action in `td`;
        adds the slot-level sensor rewards to `window` and returns the last td and the team reward."""
        live = ~env.done
        robot = torch.zeros(env.B, device=self.device)
        colliders = None
        for _ in range(self.K_p):
            if count_slots:
                self._slots += (~env.done).sum()  # a tensor: no device sync per slot
            self.robot_policy(td)
            nxt = env.step(td).get("next")
            if window is not None:
                window += nxt.get(("sensors", "reward"))  # frozen rows add 0 after their episode ends
            robot += nxt.get(("robot", "reward")).reshape(env.B, -1).sum(-1)  # the team's; 0 on frozen rows too
            if colliders is None:  # decided at the window's communication slot, its first
                colliders = (env.window_collided & live[:, None]).sum(-1)
            td = nxt.set(("sensors", "action"), td.get(("sensors", "action")))
            if nxt.get("done").all():
                break
        return td, robot - env.cfg.eta * colliders

    def _counterfactuals(self, pairs: torch.Tensor, action: torch.Tensor):
        """The start state and sensor actions of one replayed grid per transmitting (grid, buoy) pair,
        that buoy silent, padded to a power of two with finished (frozen) grids: replay envs are
        built once per size (an env's specs cost ~0.2 ms a grid to build)."""
        n = len(pairs)
        size = max(64, 1 << (n - 1).bit_length())
        rows = torch.cat([pairs[:, 0], pairs[:1, 0].expand(size - n)])
        start = self.env.snapshot(rows)
        start["terminated"][n:] = True
        silent = action[rows].clone()
        silent[torch.arange(n, device=self.device), pairs[:, 1]] = 0
        return start, silent

    def _replay(self, start: dict[str, torch.Tensor], action: torch.Tensor) -> torch.Tensor:
        """The team reward of the window re-run from the snapshot `start` with sensor `action`."""
        size = action.shape[0]
        if size not in self._replays:
            self._replays[size] = CPPOMDPEnv(self.env.cfg, num_envs=size, device=self.device,
                                             backend=self.env.backend)
        replay = self._replays[size]
        td = replay.restore(start).set(("sensors", "action"), action)
        return self._window(replay, td)[1]


__all__ = ["SensorDecisionEnv"]
