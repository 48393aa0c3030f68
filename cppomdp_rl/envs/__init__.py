from .config import EnvConfig
from .cppomdp_env import CPPOMDPEnv
from .team_env import TeamEnv


def make_env(config: EnvConfig, num_envs: int = 1, device="cpu", seed: int | None = None,
             record_heatmaps: bool = False, backend: str = "auto") -> CPPOMDPEnv | TeamEnv:
    """The env of a config: the paper's one robot (CPPOMDPEnv, fused or tensor step), or several
    (`env.n_robots` > 1: TeamEnv, tensor step)."""
    env_cls = CPPOMDPEnv if config.n_robots == 1 else TeamEnv
    return env_cls(config, num_envs=num_envs, device=device, seed=seed, record_heatmaps=record_heatmaps,
                   backend=backend)


__all__ = ["CPPOMDPEnv", "EnvConfig", "TeamEnv", "make_env"]
