"""Independent DQN for one agent group (the robot, or the sensors), from TorchRL parts.

Each group owns: a Q-network (networks.py), a greedy `QValueModule` policy and an `EGreedyModule`
for exploration, a `DQNLoss` with a TD(0) estimator (γ), a `SoftUpdate`/`HardUpdate` target
updater, Adam, and a `TensorDictReplayBuffer` on `LazyTensorStorage`. Groups with several agents
(the DJCC buoys) learn independently: each buoy has its own Q-values, TD target and reward.
The config dataclass below is mirrored by conf/learner/dqn.yaml.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Optional

import numpy as np
import torch
from torch import nn
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import TensorDictModule, TensorDictSequential
from torchrl.data import (Categorical, LazyTensorStorage, TensorDictPrioritizedReplayBuffer,
                          TensorDictReplayBuffer)
from torchrl.data.postprocs import MultiStep
from torchrl.modules import DistributionalDQNnet, DistributionalQValueModule, EGreedyModule, QValueModule
from torchrl.objectives import DistributionalDQNLoss, DQNLoss, HardUpdate, SoftUpdate, ValueEstimators

from ..envs.config import EnvConfig
from ..envs.sensor_decision_env import CREDITS
from .base import LearnerConfig
from .mixers import mixing_loss, mixing_params
from .networks import ARCHITECTURES, PRECISIONS, ROBOT_ONLY, SensorQNet, robot_qnet

GROUPS = ("robot", "sensors")
LEARNERS = ("independent", "vdn", "qmix")
TEAM_NETWORKS = ("shared", "shared_id", "independent")
RESET_PARTS = ("head", "all")
MAX_RETURN = 1e6  # C51's support bounds (env.rho and env.sigma are capped alike: envs/config.py)


@dataclass
class DQNConfig(LearnerConfig):
    algorithm: ClassVar[str] = "dqn"
    network: str = "tiled"  # "tiled" (Table I, every cell seen), "table1" (SPEC, literal), "text"
    width: int = 64  # conv channels (Table I: 64); 32 trains ~2.7x faster on a CPU
    share_params: bool = False  # sensors only: one network for all buoys, with an agent-id input
    # A team of robots (env.n_robots > 1): "shared" (one network; a robot tells itself from its
    # teammates by its observation), "shared_id" (one network with a one-hot robot id), "independent"
    # (a network per robot, evaluated in one call).
    team_network: str = "shared"
    lr: float = 1e-3  # Table II's ζ = 1e-5 does not move in 10^4-10^5 steps (docs/fidelity.md)
    lr_end: Optional[float] = None  # the lr falls linearly to this over each phase; null: constant (the paper's)
    gamma: float = 0.95  # Table II's λ; for the sensors, per decision (K_p slots)
    n_steps: int = 1  # robot only: n-step TD targets (1 = the paper's one-step DQN)
    double_dqn: bool = False
    loss_function: str = "l2"  # "l2" | "smooth_l1" | "l1"
    batch_size: int = 128
    buffer_size: int = 50_000  # transitions
    updates_per_batch: int = 4  # gradient steps per collected batch
    warmup: int = 1_000  # transitions in the buffer before the first gradient step
    target_update: str = "soft"  # "soft" | "hard"
    tau: float = 0.01  # soft update rate
    hard_update_period: int = 500  # gradient steps between hard copies
    eps_init: float = 0.9
    eps_end: float = 0.1
    eps_fraction: float = 1.0  # fraction of each phase over which ε anneals
    explore_probs: Optional[list[float]] = None  # ε's random action: these action probabilities (None: uniform)
    max_grad_norm: float = 10.0
    reset_between_rounds: bool = False  # the paper's curves reset the networks every round
    clear_buffer_each_phase: bool = True  # the other group changed: old transitions are stale
    # learners/mixers.py: "independent" (the paper: one DQN per buoy), or a joint value mixed from the
    # agents' ("vdn", "qmix") fitted to the team reward; the buoys' (envs/sensor_decision_env.py), or a
    # team of robots' (env.n_robots > 1: the robots' summed reward).
    learner: str = "independent"
    credit: str = "window"  # an independent buoy's reward: "window" (SPEC) or "difference"
    mixing_embed_dim: int = 32  # qmix: the mixer's hidden width
    # Sample-efficiency options (Hessel et al. 2018's Rainbow parts, LayerNorm as in PQN); all off is
    # the paper's DQN. prioritized: replay sampled ∝ |TD error|^α with importance weights^β
    # (TorchRL's TensorDictPrioritizedReplayBuffer; the loss writes the priorities).
    prioritized: bool = False
    priority_alpha: float = 0.6
    priority_beta: float = 0.4
    dueling: bool = False  # robot only: Q = V + A - mean(A) from the trunk's features (Wang et al. 2016)
    layer_norm: bool = False  # robot only: LayerNorm on the trunk's features and in the head
    # Distributional DQN (C51, Bellemare et al. 2017), one robot only: the network gives each action a
    # distribution over `atoms` returns evenly spaced on [v_min, v_max], fitted by TorchRL's
    # DistributionalDQNLoss (cross-entropy to the projected target, the next action picked by the
    # online network, so double_dqn must be true); greedy acts on the expected return. 0: a scalar Q.
    # The default support holds every return of the robot's reward: −σ/(1−γ) ≥ −4.4 and ρ + σ/(1−γ) ≤ 14.4.
    atoms: int = 0
    v_min: float = -5.0
    v_max: float = 15.0
    # Periodic resets (Nikishin et al. 2022; D'Oro et al. 2023 at high replay ratios): every
    # `reset_every` gradient steps the `reset_part` ("head": the layers after the convolutions;
    # "all") is re-drawn as at initialisation and blended, θ ← reset_keep·θ + (1 − reset_keep)·θ_fresh
    # (0: a full reset; shrink and perturb, Ash & Adams 2020, above 0); the target network takes the
    # same weights and Adam forgets their moments. The replay buffer stays. 0: never.
    reset_every: int = 0
    reset_part: str = "head"
    reset_keep: float = 0.0
    # Learning from a planner's demonstrations (DQfD, Hester et al. 2018), robot only; a departure
    # from the paper's method (docs/fidelity.md). At the start of each robot phase the planner
    # ("belief": the same information as the robot; "oracle": the true map) plays `demo_episodes`
    # episodes with the phase's sender into a demonstration buffer that is never overwritten; each
    # minibatch then takes a `demo_share` of its rows from it, and their loss adds `demo_weight` ×
    # the large-margin loss max_a [Q(s, a) + margin·(a ≠ a_E)] − Q(s, a_E); demo_pretrain_steps
    # gradient steps on the demonstrations alone come first, as in DQfD. null: the paper's DQN.
    demo_planner: Optional[str] = None
    demo_episodes: int = 1_000
    demo_share: float = 0.25
    demo_margin: float = 0.8
    demo_weight: float = 1.0
    demo_pretrain_steps: int = 0  # gradient steps on the demonstrations alone before the phase plays

    @staticmethod
    def associated_class() -> type:
        return DQNLearner

    def validate(self, name: str, n_actions: int | None = None) -> "DQNConfig":
        """Range checks; with `n_actions`, also the checks that depend on the group's action count."""
        def need(ok, key, allowed):
            if not ok:
                raise ValueError(f"{name}.{key}={getattr(self, key)!r} is invalid: must be {allowed}")

        from ..envs.config import finite_in  # every float key: finite and in a stated range

        need(self.network in ARCHITECTURES, "network", f"one of {ARCHITECTURES}")
        need(self.width >= 1, "width", ">= 1")
        need(finite_in(self.lr, 0, 1, open_lo=True), "lr", "finite, in (0, 1]")
        need(self.lr_end is None or finite_in(self.lr_end, 0, self.lr, open_lo=True), "lr_end",
             f"null or finite, in (0, lr={self.lr}]")
        need(isinstance(self.n_steps, int) and self.n_steps >= 1, "n_steps", "an integer >= 1")
        # Mixing: the buoys, or a team of robots (env.n_robots > 1, checked with the env: config/schema.py).
        need(self.learner in LEARNERS, "learner", f"one of {LEARNERS}")
        if self.learner != "independent":
            need(not self.double_dqn, "double_dqn",
                 f"False with learner={self.learner!r} (QMixerLoss bootstraps from the target's greedy actions)")
        if name == "sensors":  # a buoy's step already spans K_p slots; its reward is per buoy
            need(self.n_steps == 1, "n_steps", "1 for the sensors")
            need(self.credit in CREDITS, "credit", f"one of {CREDITS}")
            if self.learner != "independent":
                need(self.credit == "window", "credit",
                     f"'window' with learner={self.learner!r} (a mixing learner learns from the team reward)")
        else:  # a robot's reward is its own: nothing to credit
            need(self.credit == "window", "credit", "'window' for the robot")
        need(self.team_network in TEAM_NETWORKS, "team_network", f"one of {TEAM_NETWORKS}")
        if self.team_network != "shared":
            need(name == "robot", "team_network", "'shared' for the sensors (share_params is theirs)")
            need(not (self.dueling or self.layer_norm), "team_network",
                 "'shared' with dueling or layer_norm (the per-robot networks have the plain head)")
            need(self.network not in ROBOT_ONLY, "team_network", f"'shared' with network={self.network!r}")
        need(self.mixing_embed_dim >= 1, "mixing_embed_dim", ">= 1")
        need(finite_in(self.priority_alpha, 0, 1), "priority_alpha", "in [0, 1]")
        need(finite_in(self.priority_beta, 0, 1), "priority_beta", "in [0, 1]")
        if name == "sensors":
            for key in ("dueling", "layer_norm"):
                need(not getattr(self, key), key, "False for the sensors (the robot's network only)")
            need(not (self.prioritized and self.learner != "independent"), "prioritized",
                 f"False with learner={self.learner!r} (the mixing loss writes no per-sample priority)")
        if self.demo_planner is not None:
            from ..planners import PLANNERS

            need(name == "robot", "demo_planner", "null for the sensors (the planners plan the robot's moves)")
            need(self.demo_planner in PLANNERS, "demo_planner", f"null or one of {sorted(PLANNERS)}")
            need(not self.prioritized, "prioritized", "False with demo_planner (a minibatch mixes two buffers)")
            need(round(self.batch_size * self.demo_share) >= 1, "demo_share",
                 f"at least one row of batch_size={self.batch_size}")
        need(isinstance(self.demo_episodes, int) and self.demo_episodes >= 1, "demo_episodes", "an integer >= 1")
        need(finite_in(self.demo_share, 0, 1, open_lo=True) and self.demo_share < 1, "demo_share", "in (0, 1)")
        need(finite_in(self.demo_margin, 0, 1e3), "demo_margin", "in [0, 1000]")
        need(finite_in(self.demo_weight, 0, 1e3), "demo_weight", "in [0, 1000]")
        need(isinstance(self.demo_pretrain_steps, int) and self.demo_pretrain_steps >= 0, "demo_pretrain_steps",
             "an integer >= 0")
        if self.dueling or self.layer_norm:
            need(self.network == "tiled", "network", "'tiled' with dueling or layer_norm")
        need(isinstance(self.atoms, int) and (self.atoms == 0 or self.atoms >= 2), "atoms", "0 or an integer >= 2")
        need(finite_in(self.v_min, -MAX_RETURN, MAX_RETURN), "v_min", f"finite, in [-{MAX_RETURN:g}, {MAX_RETURN:g}]")
        need(finite_in(self.v_max, self.v_min, MAX_RETURN) and self.v_max > self.v_min, "v_max",
             f"finite, above v_min={self.v_min} and at most {MAX_RETURN:g}")
        if self.atoms:
            need(name == "robot", "atoms", "0 for the sensors (C51 is the robot's option)")
            need(self.double_dqn, "double_dqn", "True with atoms (TorchRL's DistributionalDQNLoss always "
                 "picks the next action with the online network)")
            need(self.loss_function == "l2", "loss_function", "'l2' with atoms (C51's loss is a cross-entropy)")
            need(self.learner == "independent", "learner", "'independent' with atoms")
            need(self.demo_planner is None, "demo_planner", "null with atoms (the large margin is on scalar Q-values)")
        need(isinstance(self.reset_every, int) and self.reset_every >= 0, "reset_every", "an integer >= 0")
        need(self.reset_part in RESET_PARTS, "reset_part", f"one of {RESET_PARTS}")
        if self.reset_every:
            need(name == "robot", "reset_every", "0 for the sensors (resets are the robot's option)")
            need(self.reset_part == "all" or self.network == "tiled", "reset_part",
                 f"'all' with network={self.network!r} (only the tiled network has a head apart from its convolutions)")
        need(finite_in(self.reset_keep, 0, 1) and self.reset_keep < 1, "reset_keep", "in [0, 1)")
        need(finite_in(self.gamma, 0, 1), "gamma", "in [0, 1]")
        need(self.loss_function in ("l2", "smooth_l1", "l1"), "loss_function", "'l2', 'smooth_l1' or 'l1'")
        need(self.batch_size >= 1, "batch_size", ">= 1")
        need(self.buffer_size >= self.batch_size, "buffer_size", f">= batch_size={self.batch_size}")
        need(self.updates_per_batch >= 0, "updates_per_batch", ">= 0")
        need(self.warmup >= 0, "warmup", ">= 0")
        need(self.target_update in ("soft", "hard"), "target_update", "'soft' or 'hard'")
        need(finite_in(self.tau, 0, 1, open_lo=True), "tau", "in (0, 1]")
        need(self.hard_update_period >= 1, "hard_update_period", ">= 1")
        need(finite_in(self.eps_end, 0, 1), "eps_end", "in [0, 1]")
        need(finite_in(self.eps_init, self.eps_end, 1), "eps_init", f"in [eps_end={self.eps_end}, 1]")
        need(finite_in(self.eps_fraction, 0, 1, open_lo=True), "eps_fraction", "in (0, 1]")
        need(finite_in(self.max_grad_norm, 0, 1e6, open_lo=True), "max_grad_norm", "finite, in (0, 1e6]")
        if self.explore_probs is not None:
            p = self.explore_probs
            need(len(p) >= 1 and all(finite_in(x, 0, 1) for x in p) and abs(sum(p) - 1) < 1e-3, "explore_probs",
                 "null or a list of probabilities in [0, 1] summing to 1")
            if n_actions is not None:
                need(len(p) == n_actions, "explore_probs", f"null or {n_actions} probabilities, one per {name} action")
        return self


class WeightedCategorical(Categorical):
    """A Categorical action spec whose `rand()` draws with given probabilities.

    TorchRL's EGreedyModule replaces an action by `spec.rand()` with probability ε, uniform over
    the actions. For DJCC buoys uniform means transmitting half the time: nine buoys then collide
    on almost every slot and learn silence before anything else. Drawing the random action as
    ALOHA does (transmit w.p. 1/G) explores around a schedule that can deliver.
    """

    def __init__(self, probs: list[float], shape, device):
        super().__init__(len(probs), shape=shape, device=device)
        self.probs = torch.tensor(probs, dtype=torch.float, device=device)

    def rand(self, shape=None) -> torch.Tensor:
        out = torch.Size([*(shape or ()), *self.shape])
        draws = torch.multinomial(self.probs, max(out.numel(), 1), replacement=True)  # weights need no normalising
        return draws[: out.numel()].view(out).to(self.dtype)


class NonFiniteLoss(RuntimeError):
    pass


def greedy_policy(group: str, cfg: DQNConfig, env_cfg: EnvConfig, device: torch.device | str = "cpu",
                  precision: str = "fp32") -> TensorDictSequential:
    """The group's Q-network and greedy `QValueModule`, and nothing else: what evaluating a
    trained policy needs (no optimizer, no replay buffer, no target network)."""
    if group == "robot" and env_cfg.n_robots > 1 and cfg.team_network != "shared":  # a network per robot
        net = SensorQNet(cfg.network, env_cfg.n_robots, env_cfg.robot_actions, env_cfg.aoi_max,
                         share_params=cfg.team_network == "shared_id",
                         N=env_cfg.N, block=env_cfg.block, width=cfg.width, channels=4)
    elif group == "robot":
        net = robot_qnet(cfg.network, env_cfg.robot_actions, env_cfg.aoi_max, N=env_cfg.N, block=env_cfg.block, width=cfg.width,
                         dueling=cfg.dueling, layer_norm=cfg.layer_norm, atoms=cfg.atoms)
    else:
        net = SensorQNet(cfg.network, env_cfg.n_sensors, env_cfg.sensor_actions, env_cfg.aoi_max,
                         share_params=cfg.share_params, N=env_cfg.N, block=env_cfg.block, width=cfg.width)
    net.set_precision(precision)
    keys = {k: (group, k) for k in ("observation", "action", "action_value", "chosen_action_value")}
    qnet = TensorDictModule(net, in_keys=[keys["observation"]], out_keys=[keys["action_value"]]).to(device)
    if cfg.atoms:
        return DistributionalGreedy(qnet, torch.linspace(cfg.v_min, cfg.v_max, cfg.atoms, device=device),
                                    keys["action_value"], keys["action"])
    qvalue = QValueModule(action_space="categorical", action_value_key=keys["action_value"],
                          out_keys=[keys["action"], keys["action_value"], keys["chosen_action_value"]])
    return TensorDictSequential(qnet, qvalue)


class DistributionalGreedy(TensorDictSequential):
    """C51's greedy policy: the Q-network's logits [*, atoms, actions] → log-probabilities over the
    atoms → the action of the highest expected return. TorchRL's DistributionalQValueActor, with the
    group's nested keys (the actor writes a top-level "action"); DistributionalDQNLoss reads the
    `support` buffer and `action_space` from it."""

    action_space = "categorical"

    def __init__(self, qnet: TensorDictModule, support: torch.Tensor, action_value_key, action_key):
        super().__init__(qnet, DistributionalDQNnet(in_keys=[action_value_key], out_keys=[action_value_key]),
                         DistributionalQValueModule("categorical", support=support, action_value_key=action_value_key,
                                                    out_keys=[action_key, action_value_key]))
        self.register_buffer("support", support)


class DQNLearner:
    """The learning machinery of one group; `explore` acts ε-greedily, `greedy` acts greedily
    (the `Learner` protocol, learners/base.py)."""

    greedy_policy = staticmethod(greedy_policy)

    def __init__(self, group: str, cfg: DQNConfig, env_cfg: EnvConfig, device: torch.device | str = "cpu",
                 precision: str = "fp32", compile: bool = False, demo_capacity: int = 0):
        if group not in GROUPS:
            raise ValueError(f"group={group!r} is unknown: choose one of {GROUPS}")
        if precision not in PRECISIONS:
            raise ValueError(f"precision={precision!r} is invalid: choose one of {PRECISIONS}")
        self.precision, self.compile = precision, compile
        # Rows the demonstration buffer holds (training/demonstrations.py: capacity); 0: demo_episodes × K.
        self.demo_capacity = demo_capacity or (cfg.demo_episodes * env_cfg.K if cfg.demo_planner else 0)
        self.group, self.cfg, self.env_cfg, self.device = group, cfg, env_cfg, torch.device(device)
        if group == "robot":  # several robots share one network, trained on every robot's transitions
            n_actions, self.shape = env_cfg.robot_actions, ((env_cfg.n_robots,) if env_cfg.n_robots > 1 else ())
        else:
            n_actions, self.shape = env_cfg.sensor_actions, (env_cfg.n_sensors,)
        self.n_actions = n_actions
        cfg.validate(group, n_actions)
        if cfg.team_network != "shared" and not self.shape:
            raise ValueError(f"{group}.team_network={cfg.team_network!r} is invalid: one robot has one network "
                             "(env.n_robots > 1, or 'shared')")
        for key in ("atoms", "reset_every"):  # the robot's options for one robot (sensors: refused by validate)
            if getattr(cfg, key) and self.shape:
                raise ValueError(f"{group}.{key}={getattr(cfg, key)} is invalid: one robot only (env.n_robots=1, or 0)")
        if cfg.learner != "independent" and not self.shape:
            raise ValueError(f"{group}.learner={cfg.learner!r} is invalid: one robot has nothing to mix "
                             "(env.n_robots > 1, or 'independent')")
        probs = cfg.explore_probs
        self.spec = (Categorical(n_actions, shape=self.shape, device=self.device) if probs is None
                     else WeightedCategorical(probs, shape=self.shape, device=self.device))
        self.keys = {k: (group, k) for k in ("observation", "action", "action_value", "chosen_action_value", "reward", "done", "terminated")}
        self._build()

    # ------------------------------------------------------------------ construction
    def _build(self):
        c, k = self.cfg, self.keys
        self.greedy = greedy_policy(self.group, c, self.env_cfg, self.device, self.precision)
        if self.compile:
            # In place (nn.Module.compile): the parameters, their names and the state dict stay the
            # module's own, so the loss's online and target parameters, which TorchRL swaps into this
            # module for each call, run through the same compiled graphs. Dynamic shapes: the sender acts
            # on a varying number of grids (those on a communication slot), which would recompile.
            self.greedy[0].module.compile(dynamic=True)
        anneal_never = 1  # ε is set from the phase's progress by `set_progress`, not stepped
        self.egreedy = EGreedyModule(self.spec, eps_init=float(c.eps_init), eps_end=float(c.eps_end),
                                     annealing_num_steps=anneal_never, action_key=k["action"], device=self.device)
        self.egreedy.eps.fill_(c.eps_init)
        self.explore = TensorDictSequential(self.greedy, self.egreedy)
        self.loss = self._make_loss()
        self.updater = self._target_updater()
        self.optim = torch.optim.Adam(self.loss.parameters(), lr=c.lr, foreach=True)
        # With demonstrations, a minibatch is this buffer's batch_size rows plus n_demo of the planner's.
        self.n_demo = round(c.batch_size * c.demo_share) if c.demo_planner is not None else 0
        storage = LazyTensorStorage(c.buffer_size, device=self.device)
        if c.prioritized:  # new transitions enter at the highest priority so far; the loss writes "td_error"
            self.buffer = TensorDictPrioritizedReplayBuffer(alpha=c.priority_alpha, beta=c.priority_beta,
                                                            storage=storage, batch_size=c.batch_size,
                                                            priority_key="td_error")
        else:
            self.buffer = TensorDictReplayBuffer(storage=storage, batch_size=c.batch_size - self.n_demo)
        # The planner's transitions (demo_planner), filled by training/demonstrations.py at the start of
        # each robot phase, in a buffer sized so that they never overwrite each other.
        self.demos = None
        if c.demo_planner is not None:
            self.demos = TensorDictReplayBuffer(storage=LazyTensorStorage(self.demo_capacity, device=self.device),
                                                batch_size=self.n_demo)
        self.multistep = None
        if c.n_steps > 1:
            g = self.group
            self.multistep = MultiStep(gamma=c.gamma, n_steps=c.n_steps)
            self.multistep.done_key, self.multistep.mask_key = (g, "done"), None
            self.multistep.done_keys, self.multistep.reward_keys = [(g, "done"), (g, "terminated")], [(g, "reward")]
        self.grad_steps = 0

    @property
    def mixes(self) -> bool:
        """A group with a mixed joint value (`sensors.learner=vdn|qmix`, or `robot.learner` for a team
        of robots; learners/mixers.py)."""
        return self.cfg.learner != "independent"

    def _make_loss(self):
        """TorchRL's DQNLoss on the group's own reward, with a TD(0) estimator and a target network
        (a mixing learner: QMixerLoss on the team's reward)."""
        c, k = self.cfg, self.keys
        if self.mixes:
            return mixing_loss(self.greedy, c, k, self.env_cfg, self.device)
        if c.atoms:  # C51: TD0 is built in (γ^n with n-step targets); the priority is each row's cross-entropy
            loss = DistributionalDQNLoss(self.greedy, gamma=c.gamma, delay_value=True)
            loss.set_keys(action_value=k["action_value"], action=k["action"], reward=k["reward"], done=k["done"],
                          terminated=k["terminated"])
            return loss
        loss = DQNLoss(self.greedy, action_space="categorical", delay_value=True, double_dqn=c.double_dqn,
                       loss_function=c.loss_function)
        loss.set_keys(action_value=k["action_value"], action=k["action"], value=k["chosen_action_value"],
                      reward=k["reward"], done=k["done"], terminated=k["terminated"])
        loss.make_value_estimator(ValueEstimators.TD0, gamma=c.gamma)
        return loss

    def _target_updater(self):
        c = self.cfg
        if c.target_update == "soft":
            return SoftUpdate(self.loss, tau=c.tau)
        return HardUpdate(self.loss, value_network_update_interval=c.hard_update_period)

    def _value_params(self) -> list[torch.Tensor]:
        """The trained parameters (what the gradient norm is clipped over)."""
        if self.mixes:
            return mixing_params(self.loss)
        return list(self.loss.value_network_params.values(True, True))

    def reset_parameters(self):
        """Fresh networks, optimizer and buffer (the paper's reset between rounds)."""
        self._build()

    def start_phase(self, round: int) -> None:
        """From round 2 on, fresh networks with `reset_between_rounds` (the paper's reset), else an
        empty replay buffer with `clear_buffer_each_phase`."""
        if self.cfg.reset_between_rounds and round > 1:
            self.reset_parameters()
        elif self.cfg.clear_buffer_each_phase:
            self.buffer.empty()

    def start_chunk(self, seed: int) -> None:
        if self.cfg.prioritized:
            # TorchRL's PrioritizedSampler draws from numpy's global generator, which no checkpoint
            # holds: seeded per chunk, a run resumed at a chunk boundary samples as the uninterrupted one.
            np.random.seed(seed)

    def _zero_unfilled(self) -> None:
        """The replay storage is allocated with torch.empty: its rows past len(buffer) (never written,
        or left by a phase whose buffer was emptied) hold whatever memory held. Zeroed before a
        checkpoint, so identical runs write identical buffers; sampling reads only the first len(buffer) rows."""
        storage = self.buffer.storage
        if storage.initialized and len(storage) < storage.max_size:
            storage._storage[len(storage):].zero_()

    # ------------------------------------------------------------------ exploration
    def set_progress(self, fraction: float) -> float:
        c = self.cfg
        f = min(1.0, fraction / c.eps_fraction)
        eps = c.eps_init + (c.eps_end - c.eps_init) * f
        self.egreedy.eps.fill_(eps)
        if c.lr_end is not None:  # from the phase's progress, as ε: a resumed run sets the same
            for group in self.optim.param_groups:
                group["lr"] = c.lr + (c.lr_end - c.lr) * min(1.0, fraction)
        return eps

    @property
    def eps(self) -> float:
        return float(self.egreedy.eps)

    # ------------------------------------------------------------------ data and updates
    def _learns_from(self) -> str:
        """Whose reward and done flags the loss reads: the group's own ("next", group, *), one per
        agent; a mixing learner's are the team's (learners/mixers.py)."""
        return "team" if self.mixes else self.group

    def transitions(self, batch: TensorDictBase) -> TensorDictBase:
        """The group's (o, a, r, o', done, terminated) from a collected batch, flattened."""
        k = self.keys
        g = self.group
        who = self._learns_from()
        reward = batch.get(("next", who, "reward"), None)
        if reward is None:  # a team of robots: the team's reward is the robots' sum
            reward = batch.get(("next", g, "reward")).sum(-2)
        out = TensorDict(
            {
                k["observation"]: batch.get(k["observation"]),
                k["action"]: batch.get(k["action"]),
                ("next", g, "observation"): batch.get(("next", g, "observation")),
                ("next", who, "reward"): reward,
            },
            batch_size=batch.batch_size,
        )
        per_agent = who == g and len(self.shape)  # the env's flags are per grid: one per agent here
        reward_shape = out.get(("next", who, "reward")).shape
        for flag in ("done", "terminated"):
            v = batch.get(("next", flag))
            out.set(("next", g, flag) if who == g else ("next", flag),
                    v.unsqueeze(-2).expand(reward_shape) if per_agent else v)
        if self.multistep is not None:
            out = self._n_step(out)
        return out.reshape(-1)

    def _n_step(self, out: TensorDictBase) -> TensorDictBase:
        """[envs, time] one-step transitions → n-step ones (TorchRL's MultiStep: reward sums,
        shifted next observation, `steps_to_next_obs` for γ^n in the TD0 estimator).

        MultiStep shifts the next observation but not the done flags: a window that ends at a
        terminal slot would bootstrap from the terminal observation. The flags are gathered here
        from the window's last slot."""
        g = self.group
        flags = {f: out.get(("next", g, f)) for f in ("done", "terminated")}
        out = self.multistep(out)
        steps = out.get("steps_to_next_obs")
        last = (torch.arange(steps.shape[-1], device=steps.device) + steps - 1)[..., None]  # [E, T, 1]
        for f, v in flags.items():
            out.set(("next", g, f), v.gather(-2, last))
        if self.cfg.atoms:  # C51's loss broadcasts γ^n over the atoms: one per row, [E, T, 1]
            out.set("steps_to_next_obs", steps.unsqueeze(-1))
        return out.exclude("gamma", "nonterminal", ("next", "original_reward"))

    def add(self, batch: TensorDictBase) -> int:
        data = self.transitions(batch).to(self.device)
        self.buffer.extend(data)
        return data.numel()

    def update(self) -> float | None:
        """`updates_per_batch` gradient steps; the mean loss, or None while warming up."""
        c = self.cfg
        if len(self.buffer) < max(c.warmup, c.batch_size) or c.updates_per_batch == 0:
            return None
        total = 0.0
        for _ in range(c.updates_per_batch):
            sample = self.buffer.sample()
            demo = self.demos.sample() if self.n_demo else None
            total += self._step(sample, demo)
        return total / c.updates_per_batch

    def pretrain(self, steps: int) -> float | None:
        """`steps` gradient steps on the demonstrations alone (DQfD's pre-training): TD and
        large-margin loss on batch_size of the planner's transitions each; the mean loss."""
        total = 0.0
        for _ in range(steps):
            total += self._step(None, self.demos.sample(self.cfg.batch_size))
        return total / steps if steps else None

    def _step(self, sample: TensorDictBase | None, demo: TensorDictBase | None) -> float:
        """One gradient step: the TD loss on the replay rows and the demonstrations together, plus
        the large-margin loss on the demonstrations; then the priorities and the target network."""
        c = self.cfg
        if demo is not None:
            keys = self.buffer_keys(demo)
            rows = demo.select(*keys) if sample is None else torch.cat([sample.select(*keys), demo.select(*keys)])
        else:
            rows = sample
        loss = self.loss(rows)["loss"]
        if demo is not None:
            q = self.greedy[0](demo.select(self.keys["observation"]).clone()).get(self.keys["action_value"])
            loss = loss + c.demo_weight * large_margin_loss(q.float(), demo.get(self.keys["action"]), c.demo_margin)
        self._descend(loss, "DQN")
        if c.prioritized:
            self.buffer.update_tensordict_priority(rows)
        self.updater.step()
        self.grad_steps += 1
        if c.reset_every and self.grad_steps % c.reset_every == 0:
            self.reset_weights()
        return loss.item()

    def reset_weights(self) -> None:
        """A periodic reset (`reset_every`): the `reset_part`'s parameters re-drawn as a fresh network's
        and blended with `reset_keep` of the old; the target network takes them too, and Adam
        forgets their moments. Not written in TorchRL; the fresh draw comes from torch's generator,
        which a checkpoint holds, so a resumed run resets to the same weights."""
        c = self.cfg
        net = self.greedy[0].module
        part = net if c.reset_part == "all" else nn.ModuleList(list(net)[2:])  # tiled: ObsScale, ConvNet, head
        chosen = {id(p) for p in part.parameters()}
        fresh = TensorDict.from_module(greedy_policy(self.group, c, self.env_cfg, self.device, self.precision))
        online, target = self.loss.value_network_params, self.loss.target_value_network_params
        with torch.no_grad():
            for key, p in online.items(True, True):
                if id(p) in chosen:
                    p.mul_(c.reset_keep).add_(fresh.get(key), alpha=1 - c.reset_keep)
                    target.get(key).copy_(p)
                    self.optim.state.pop(p, None)

    def _descend(self, loss: torch.Tensor, what: str) -> None:
        """One optimizer step on `loss` with the gradient norm clipped; a NonFiniteLoss first if it is not finite."""
        if not torch.isfinite(loss):
            raise NonFiniteLoss(f"{self.group} {what} loss is {loss.item()} at gradient step {self.grad_steps}")
        self.optim.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(self._value_params(), self.cfg.max_grad_norm)
        self.optim.step()

    def buffer_keys(self, demo: TensorDictBase) -> list:
        """The keys of a replay row (what `transitions` writes; the buffers add their own "index")."""
        return [k for k in demo.keys(True, True) if k != "index"]

    def add_demonstrations(self, batch: TensorDictBase) -> int:
        data = self.transitions(batch).to(self.device)
        self.demos.extend(data)
        return data.numel()

    # ------------------------------------------------------------------ state
    def state_dict(self, with_buffer: bool = True) -> dict:
        state = {
            "loss": self.loss.state_dict(), "optim": self.optim.state_dict(), "eps": self.eps,
            "grad_steps": self.grad_steps, "updater_counter": getattr(self.updater, "counter", 0),
        }
        if with_buffer:
            self._zero_unfilled()
            state["buffer"] = self.buffer.state_dict()
            if self.demos is not None:
                state["demos"] = self.demos.state_dict()
            if self.cfg.prioritized:
                state["buffer"]["_sampler"] = self._priorities()
        return state

    def _priorities(self) -> dict:
        """The prioritized sampler's state as tensors. TorchRL's own holds its C++ segment trees,
        which a checkpoint loaded with weights_only cannot hold; the trees are rebuilt from these."""
        s, n = self.buffer._sampler, len(self.buffer.storage)
        values = torch.as_tensor(s._sum_tree[np.arange(n)], dtype=torch.float32) if n else torch.zeros(0)
        return {"priorities": values, "max_priority": tuple(torch.as_tensor(v) for v in s._max_priority)}

    def _load_priorities(self, saved: dict) -> None:
        s, values = self.buffer._sampler, saved["priorities"].numpy()
        idx = np.arange(values.size)
        if values.size:
            s._sum_tree.update(idx, values)
            s._min_tree.update(idx, values)
        s._max_priority = saved["max_priority"]

    def load_state_dict(self, state: dict):
        self.loss.load_state_dict(state["loss"])
        self.optim.load_state_dict(state["optim"])
        self.egreedy.eps.fill_(state["eps"])
        self.grad_steps = state["grad_steps"]
        if hasattr(self.updater, "counter"):
            self.updater.counter = state["updater_counter"]
        if "demos" in state:
            self.demos.load_state_dict(state["demos"])
        if "buffer" in state:
            buffer = dict(state["buffer"])
            if self.cfg.prioritized:  # the sampler's own state comes from its tensors (state_dict)
                saved = buffer.pop("_sampler")
                buffer["_sampler"] = self.buffer._sampler.state_dict()
            self.buffer.load_state_dict(buffer)
            if self.cfg.prioritized:
                self._load_priorities(saved)

    def policy_state_dict(self) -> dict:
        return self.greedy.state_dict()


def large_margin_loss(q: torch.Tensor, expert: torch.Tensor, margin: float) -> torch.Tensor:
    """DQfD's supervised loss (Hester et al. 2018, eq. 2), mean over rows: max_a [Q(s, a) + margin ·
    (a ≠ a_E)] − Q(s, a_E). Zero once the demonstrated action leads every other by the margin."""
    expert = expert.long().unsqueeze(-1)
    penalty = torch.full_like(q, margin).scatter(-1, expert, 0.0)
    return ((q + penalty).amax(-1) - q.gather(-1, expert).squeeze(-1)).mean()


__all__ = ["DQNConfig", "DQNLearner", "LEARNERS", "greedy_policy", "large_margin_loss", "NonFiniteLoss",
           "WeightedCategorical"]
