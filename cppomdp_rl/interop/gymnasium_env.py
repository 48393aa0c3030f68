"""The robot alone as a Gymnasium env: one grid, the sensor side a named heuristic sender or a
finished run's sender (its learned sensors).

    from cppomdp_rl.interop import RobotEnv
    env = RobotEnv(task="muling", channel="centralized", sender="closest")
    env = RobotEnv.from_run("experiments/results/reproduce/cjcc_muling_s0")  # CJCC's learned sensor
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

The observation is the robot's [4, N, N] uint8 map (belief, AoI, its own and the vessel's
position); the action one of 4 moves; the reward the robot's. `reset(seed=s)` draws the same
episodes as `CPPOMDPEnv(num_envs=1, seed=s)`; a later `reset()` plays that grid's next episode.
At the end of an episode `info` holds its N_step and success.
"""

from __future__ import annotations

import gymnasium
import torch

from ..envs import CPPOMDPEnv, EnvConfig
from .spaces import robot_space, run_sender, sender_factory, step


class RobotEnv(gymnasium.Env):
    metadata = {"render_modes": []}

    def __init__(self, sender="closest", backend: str = "auto", env_cfg: EnvConfig | None = None,
                 **env_keys):
        """`sender`: a sender's name (senders.SENDERS) or a `seed -> sender` factory."""
        if env_cfg is not None and env_keys:
            raise ValueError(f"give env_cfg or env keys, not both (got {sorted(env_keys)})")
        self.cfg = env_cfg.validate() if env_cfg is not None else EnvConfig.from_kwargs(**env_keys)
        self.make_sender, self.backend = sender_factory(sender, self.cfg), backend
        self._env = CPPOMDPEnv(self.cfg, num_envs=1, seed=0, backend=backend)
        self.observation_space, self.action_space = robot_space(self._env)
        self._td, self._ended = None, False

    @classmethod
    def from_run(cls, run_dir, backend: str = "auto") -> "RobotEnv":
        """The robot alone in a finished run's world, with that run's sender (training/load.py)."""
        env_cfg, senders = run_sender(run_dir)
        return cls(sender=senders, backend=backend, env_cfg=env_cfg)

    def _obs(self):
        return self._td.get(("robot", "observation"))[0].cpu().numpy()

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None or self._td is None:
            s = int(self.np_random.integers(2**31)) if seed is None else int(seed)
            self._env = CPPOMDPEnv(self.cfg, num_envs=1, seed=s, backend=self.backend)
            self._sender = self.make_sender(s)
            self._td = self._env.reset()
        elif not self._ended:
            self._td.set("_reset", torch.ones(1, 1, dtype=torch.bool, device=self._env.device))
            self._td = self._env.reset(self._td).exclude("_reset")
        self._ended = False
        return self._obs(), {}

    def step(self, action):
        if self._td is None:
            raise RuntimeError("call reset() before step()")
        with torch.no_grad():  # a learned sender acts greedily
            self._sender(self._td)
        nxt, self._td = step(self._env, self._td, torch.tensor([int(action)]), self._td.get(("sensors", "action")))
        terminated, truncated = bool(nxt.get("terminated")[0]), bool(nxt.get("truncated")[0])
        obs = nxt.get(("robot", "observation"))[0].cpu().numpy()  # the episode's last slot, not the reset
        info = {}
        if terminated or truncated:
            self._ended = True  # step_and_maybe_reset already reset the grid: reset() only returns it
            ep = nxt.get("episode")
            info = {"n_step": int(ep.get("n_step")[0]), "success": bool(ep.get("success")[0])}
        return obs, float(nxt.get(("robot", "reward"))[0]), terminated, truncated, info


__all__ = ["RobotEnv"]
