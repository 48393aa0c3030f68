"""The CP-POMDP as a PettingZoo `ParallelEnv`: the robot and each sensor are agents, on one grid.

    from cppomdp_rl.interop import CPPOMDPParallelEnv
    env = CPPOMDPParallelEnv(task="debris", channel="distributed")   # robot, sensor_0 … sensor_8
    observations, infos = env.reset(seed=0)
    actions = {a: env.action_space(a).sample() for a in env.agents}
    observations, rewards, terminations, truncations, infos = env.step(actions)

Agents: "robot" (observation [4, N, N] uint8, 4 moves) and "sensor_<g>" for each of the channel's G
sensors (observation [5, N, N] uint8: the robot's four channels and the sensor's own view; one of
the channel's sensor actions). A sensor's action counts only on a communication slot (k mod K_p =
0); on the other slots the env ignores it, a no-op, and `infos[sensor]["comm_slot"]` says which
slot it is. Rewards are the env's: the robot's, and each sensor's share of its window. The episode
ends for every agent at once; `reset(seed=s)` plays the episodes of `CPPOMDPEnv(num_envs=1, seed=s)`.
"""

from __future__ import annotations

import functools

import torch
from pettingzoo import ParallelEnv

from ..envs import CPPOMDPEnv, EnvConfig
from .spaces import robot_space, sensor_space, step


class CPPOMDPParallelEnv(ParallelEnv):
    metadata = {"name": "cppomdp_v0", "render_modes": []}

    def __init__(self, backend: str = "auto", env_cfg: EnvConfig | None = None, **env_keys):
        if env_cfg is not None and env_keys:
            raise ValueError(f"give env_cfg or env keys, not both (got {sorted(env_keys)})")
        self.cfg = env_cfg.validate() if env_cfg is not None else EnvConfig.from_kwargs(**env_keys)
        self.backend = backend
        self._env = CPPOMDPEnv(self.cfg, num_envs=1, seed=0, backend=backend)
        self.possible_agents = ["robot", *(f"sensor_{g}" for g in range(self._env.G))]
        self.agents: list[str] = []
        self._robot, self._sensor = robot_space(self._env), sensor_space(self._env)
        self._td = None

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str):
        return (self._robot if agent == "robot" else self._sensor)[0]

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str):
        return (self._robot if agent == "robot" else self._sensor)[1]

    def _observations(self, td) -> tuple[dict, dict]:
        robot = td.get(("robot", "observation"))[0].cpu().numpy()
        sensors = td.get(("sensors", "observation"))[0].cpu().numpy()
        comm = td.get(("sensors", "comm_slot"))[0, :, 0].tolist()
        obs = {"robot": robot, **{f"sensor_{g}": sensors[g] for g in range(len(comm))}}
        infos = {"robot": {}, **{f"sensor_{g}": {"comm_slot": bool(c)} for g, c in enumerate(comm)}}
        return obs, infos

    def reset(self, seed: int | None = None, options: dict | None = None):
        s = int(torch.randint(2**31, ()).item()) if seed is None else int(seed)
        self._env = CPPOMDPEnv(self.cfg, num_envs=1, seed=s, backend=self.backend)
        self._td = self._env.reset()
        self.agents = list(self.possible_agents)
        return self._observations(self._td)

    def step(self, actions: dict):
        if not self.agents:
            raise RuntimeError("the episode has ended: call reset()")
        robot = torch.tensor([int(actions["robot"])])
        sensors = torch.tensor([[int(actions.get(f"sensor_{g}", 0)) for g in range(len(self.agents) - 1)]])
        nxt, self._td = step(self._env, self._td, robot, sensors)
        obs, infos = self._observations(nxt)
        reward = nxt.get(("sensors", "reward"))[0, :, 0].tolist()
        rewards = {"robot": float(nxt.get(("robot", "reward"))[0]),
                   **{f"sensor_{g}": float(r) for g, r in enumerate(reward)}}
        terminated, truncated = bool(nxt.get("terminated")[0]), bool(nxt.get("truncated")[0])
        terminations = {a: terminated for a in self.agents}
        truncations = {a: truncated for a in self.agents}
        if terminated or truncated:
            ep = nxt.get("episode")
            infos["robot"] = {"n_step": int(ep.get("n_step")[0]), "success": bool(ep.get("success")[0])}
            self.agents = []
        return obs, rewards, terminations, truncations, infos


__all__ = ["CPPOMDPParallelEnv"]
