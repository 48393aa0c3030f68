"""A Stable-Baselines3 `VecEnv` over B grids of the batched env: one step call for all of them.

    from stable_baselines3 import DQN
    from stable_baselines3.common.vec_env import VecMonitor
    from cppomdp_rl.interop import CPPOMDPVecEnv
    venv = VecMonitor(CPPOMDPVecEnv(num_envs=64, sender="closest", task="muling", channel="centralized"))
    DQN("MlpPolicy", venv).learn(10_000)

The robot is SB3's agent; the sensor side is a named heuristic sender, or a finished run's
(`CPPOMDPVecEnv.from_run(run_dir, num_envs=...)`: its learned sensors). SB3's conventions: a grid
whose episode ends is reset at once, the observation returned is the new episode's, the last one
is `infos[i]["terminal_observation"]`, and `infos[i]["TimeLimit.truncated"]` says the episode ran
out of slots rather than ended.
"""

from __future__ import annotations

import numpy as np
import torch
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from ..envs import CPPOMDPEnv, EnvConfig
from .spaces import robot_space, run_sender, sender_factory, step


class CPPOMDPVecEnv(VecEnv):
    def __init__(self, num_envs: int = 16, sender="closest", seed: int = 0, backend: str = "auto",
                 env_cfg: EnvConfig | None = None, **env_keys):
        if env_cfg is not None and env_keys:
            raise ValueError(f"give env_cfg or env keys, not both (got {sorted(env_keys)})")
        self.cfg = env_cfg.validate() if env_cfg is not None else EnvConfig.from_kwargs(**env_keys)
        self.make_sender, self.backend, self._seed = sender_factory(sender, self.cfg), backend, seed
        self.env = CPPOMDPEnv(self.cfg, num_envs=num_envs, seed=seed, backend=backend)
        self.sender = self.make_sender(seed)
        obs, act = robot_space(self.env)
        super().__init__(num_envs, obs, act)
        self._td, self._actions = None, None

    @classmethod
    def from_run(cls, run_dir, num_envs: int = 16, seed: int = 0, backend: str = "auto") -> "CPPOMDPVecEnv":
        """B grids of a finished run's world, with that run's sender (training/load.py)."""
        env_cfg, senders = run_sender(run_dir)
        return cls(num_envs=num_envs, sender=senders, seed=seed, backend=backend, env_cfg=env_cfg)

    def _robot_obs(self, td) -> np.ndarray:
        return td.get(("robot", "observation")).cpu().numpy()

    def reset(self) -> np.ndarray:
        if self._seed is not None:  # seed(): the next reset starts from the seeded grids
            self.env = CPPOMDPEnv(self.cfg, num_envs=self.num_envs, seed=self._seed, backend=self.backend)
            self.sender = self.make_sender(self._seed)
            self._seed = None
        self._td = self.env.reset()
        return self._robot_obs(self._td)

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = torch.as_tensor(np.asarray(actions), dtype=torch.long).reshape(self.num_envs)

    def step_wait(self):
        with torch.no_grad():  # a learned sender acts greedily
            self.sender(self._td)
        nxt, self._td = step(self.env, self._td, self._actions, self._td.get(("sensors", "action")))
        done = nxt.get("done").reshape(-1).cpu().numpy()
        truncated = (nxt.get("truncated") & ~nxt.get("terminated")).reshape(-1).cpu().numpy()
        last = self._robot_obs(nxt)
        ep = nxt.get("episode")
        n_step, success = ep.get("n_step").reshape(-1).tolist(), ep.get("success").reshape(-1).tolist()
        infos = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(done):
            infos[i] = {"terminal_observation": last[i], "TimeLimit.truncated": bool(truncated[i]),
                        "n_step": n_step[i], "success": bool(success[i])}
        reward = nxt.get(("robot", "reward")).reshape(-1).cpu().numpy().astype(np.float32)
        return self._robot_obs(self._td), reward, done, infos

    def seed(self, seed: int | None = None):
        self._seed = 0 if seed is None else int(seed)
        return [self._seed + i for i in range(self.num_envs)]

    def close(self) -> None:
        pass

    # One env object holds every grid: attribute calls answer for all of them.
    def get_attr(self, attr_name, indices=None):
        return [getattr(self, attr_name)] * len(self._indices(indices))

    def set_attr(self, attr_name, value, indices=None) -> None:
        setattr(self, attr_name, value)

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        return [getattr(self, method_name)(*method_args, **method_kwargs)] * len(self._indices(indices))

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False] * len(self._indices(indices))

    def _indices(self, indices):
        if indices is None:
            return range(self.num_envs)
        return [indices] if isinstance(indices, int) else list(indices)


__all__ = ["CPPOMDPVecEnv"]
