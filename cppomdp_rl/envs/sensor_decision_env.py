"""The sensors' view of the CP-POMDP: one step = one communication decision = K_p slots.

A sensor acts only at communication slots, so its transition runs from one communication slot to
the next. This wrapper steps the slot-level `CPPOMDPEnv` K_p times per call, with the given
(frozen) robot policy choosing the moves, and returns the sensors' next observation at the next
communication slot and SPEC's sensor reward: the robot's rewards summed over the window, or -η
for a buoy that transmitted into a collision. TorchRL has no semi-MDP wrapper; this is that.
"""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModuleBase
from torchrl.data import Composite
from torchrl.envs import EnvBase

from .cppomdp_env import CPPOMDPEnv

PASSED = ("episode", "slot")  # keys copied through from the slot-level env


class SensorDecisionEnv(EnvBase):
    batch_locked = True

    def __init__(self, env: CPPOMDPEnv, robot_policy: TensorDictModuleBase):
        super().__init__(batch_size=env.batch_size, device=env.device)
        self.env, self.robot_policy = env, robot_policy
        self.K_p = env.cfg.K_p
        obs = env.full_observation_spec
        self.full_observation_spec = Composite(
            sensors=obs["sensors"].clone(), episode=obs["episode"].clone(), slot=obs["slot"].clone(),
            robot=obs["robot"].clone(), shape=env.batch_size,
        )
        self.full_action_spec = Composite(sensors=env.full_action_spec["sensors"].clone(), shape=env.batch_size)
        self.full_reward_spec = Composite(sensors=env.full_reward_spec["sensors"].clone(), shape=env.batch_size)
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
        td = self._inner
        td.set(key, action)
        window = torch.zeros(self.env.B, self.env.G, 1, device=self.device)
        for _ in range(self.K_p):
            self._slots += (~self.env.done).sum()  # a tensor: no device sync per slot
            self.robot_policy(td)
            nxt = self.env.step(td).get("next")
            window += nxt.get(("sensors", "reward"))  # frozen rows add 0 after their episode ends
            td = nxt.set(("sensors", "action"), td.get(("sensors", "action")))
            if nxt.get("done").all():
                break
        self._inner = td
        out = self._outer(td)
        out.set(("sensors", "reward"), window)
        return out


__all__ = ["SensorDecisionEnv"]
