"""An outside DQN as a reference for ours: Stable-Baselines3's DQN or sb3-contrib's QR-DQN, trained
in a finished benchmark run's world and evaluated by our evaluation.

    python -m cppomdp_rl.cli.evaluate run_dir=experiments/results/reproduce/oc_muling_s0 robot=sb3_dqn \
        train_seed=0 run_test_grids=true

What is the same as the run: the env (its config), the sender (the run's), the reward, the number of
robot episodes, the number of grids stepped together, the network (our Q-network's trunk as SB3's
features extractor, our head's hidden layer as its `net_arch`), and the learner's settings where
SB3 has them: learning rate, γ, batch size, buffer size, warm-up, gradient steps per collected
batch, ε's schedule over the episodes, the target network's update (soft: τ once per gradient
step on average; hard: every `hard_update_period` gradient steps) and the gradient clip. What SB3
does its own way: the Huber loss (ours: the run's `loss_function`, L2 by default), a replay ratio
counted in vec-env steps, and its own random streams. Runs of several robots, or whose sensors
learn (the robot's training alternates with theirs), are refused.
"""

from __future__ import annotations

from pathlib import Path

import torch
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.common.vec_env import VecMonitor
from tensordict.nn import TensorDictModuleBase
from torch import nn
from torchrl.modules import ConvNet

from ..learners.networks import ObsScale, _conv_kwargs, _head_cells, channel_scales
from . import SB3_ROBOTS
from .sb3_vec_env import CPPOMDPVecEnv


class QNetTrunk(BaseFeaturesExtractor):
    """Our robot Q-network's trunk (observation scaling and the convolutions), as SB3's features
    extractor: SB3 feeds the uint8 map as floats, which `ObsScale` scales as it scales uint8."""

    def __init__(self, observation_space, network: str, aoi_max: int, N: int, block: int, width: int):
        conv, flat = _conv_kwargs(network, 4, N, block, width)
        super().__init__(observation_space, features_dim=flat)
        self.trunk = nn.Sequential(ObsScale(channel_scales(4, aoi_max)), ConvNet(**conv))

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.trunk(obs)


class StopAtEpisodes(BaseCallback):
    """Ends `learn` once `episodes` episodes have finished, and anneals ε linearly over the first
    `fraction` of them (ours anneals over the phase's episodes; SB3's over its timesteps)."""

    def __init__(self, episodes: int, eps_init: float, eps_end: float, fraction: float):
        super().__init__()
        self.episodes, self.done = episodes, 0
        self.eps = lambda: eps_end + (eps_init - eps_end) * max(0.0, 1 - self.done / max(fraction * episodes, 1))

    def _on_training_start(self) -> None:
        self.model.exploration_schedule = lambda _progress: self.eps()  # SB3 reads it every step

    def _on_step(self) -> bool:
        self.done += int(self.locals["dones"].sum())
        return self.done < self.episodes


def reference_config(cfg) -> dict:
    """SB3's constructor arguments for the robot learner of the run config `cfg` (a TrainConfig)."""
    r, b, e = cfg.robot, cfg.budget, cfg.env
    if r.network not in ("tiled", "table1", "text") or r.dueling or r.layer_norm:
        raise ValueError(f"robot.network={r.network!r} (dueling={r.dueling}, layer_norm={r.layer_norm}): the SB3 "
                         "reference takes the paper's convolutional networks with a plain head")
    per_batch = b.num_envs * b.frames_per_env  # transitions a collected batch holds
    per_update = max(per_batch // r.updates_per_batch, 1)  # env transitions per gradient step
    soft = r.target_update == "soft"
    return dict(
        learning_rate=r.lr, gamma=r.gamma, batch_size=r.batch_size, buffer_size=r.buffer_size,
        learning_starts=r.warmup, train_freq=(b.frames_per_env, "step"), gradient_steps=r.updates_per_batch,
        tau=r.tau if soft else 1.0, target_update_interval=per_update if soft else per_update * r.hard_update_period,
        max_grad_norm=r.max_grad_norm,
        policy_kwargs=dict(features_extractor_class=QNetTrunk, net_arch=_head_cells(r.network),
                           features_extractor_kwargs=dict(network=r.network, aoi_max=e.aoi_max, N=e.N,
                                                          block=e.block, width=r.width)),
    )


def train_reference(run_dir, algo: str, train_seed: int, device: str = "cpu", progress: bool = False,
                    loaded: tuple | None = None):
    """SB3's `algo` trained in the world of the benchmark run at `run_dir` (module docstring).
    `loaded`: the run's (config, sender factory) where the caller has already read it (load_run)."""
    from ..training.load import load_run

    if algo not in SB3_ROBOTS:
        raise ValueError(f"robot={algo!r} is not an SB3 reference: one of {SB3_ROBOTS}")
    if loaded is None:
        cfg, _, senders = load_run(Path(run_dir), device)
    else:
        cfg, senders = loaded
    if cfg.env.n_robots != 1 or cfg.strategy.learn_sensors:
        raise ValueError(f"run_dir={str(run_dir)!r} is {cfg.experiment}: the SB3 reference trains a robot alone with a "
                         "fixed sender (a benchmark run of one robot: OC, CC, RC, NC)")
    if algo == "sb3_qrdqn":
        from sb3_contrib import QRDQN as Algo
    else:
        from stable_baselines3 import DQN as Algo
    venv = VecMonitor(CPPOMDPVecEnv(num_envs=cfg.budget.num_envs, sender=senders, seed=train_seed,
                                    env_cfg=cfg.env, backend=cfg.env_backend))
    model = Algo("MlpPolicy", venv, seed=train_seed, device=device, verbose=0, **reference_config(cfg))
    r = cfg.robot
    episodes = cfg.budget.robot_episodes  # a benchmark run's one robot phase
    stop = StopAtEpisodes(episodes, r.eps_init, r.eps_end, r.eps_fraction)
    bound = (episodes + cfg.budget.num_envs) * cfg.env.K  # no episode is longer than K slots
    model.learn(total_timesteps=bound, callback=stop, progress_bar=progress)
    return cfg, model, stop.done


class SB3Robot(TensorDictModuleBase):
    """A trained SB3 model as our robot policy: its greedy action on ("robot", "observation")."""

    in_keys, out_keys = [("robot", "observation")], [("robot", "action")]

    def __init__(self, model):
        super().__init__()
        self.policy = model.policy

    @torch.no_grad()
    def forward(self, td):
        obs = td.get(("robot", "observation")).float()  # SB3's own preprocessing of a non-image Box
        action = self.policy._predict(obs, deterministic=True)  # the torch path of policy.predict
        return td.set(("robot", "action"), action.long().view(td.batch_size))


__all__ = ["SB3_ROBOTS", "QNetTrunk", "SB3Robot", "StopAtEpisodes", "reference_config", "train_reference"]
