"""Typed configuration of a training run, registered in Hydra's ConfigStore.

The schema makes Hydra reject a misspelt key or a wrongly typed value at start-up; `validate`
then checks ranges and cross-field rules and raises a `ValueError` naming the key, before the run
writes anything. conf/ holds the yaml files that fill this schema: scenario/, strategy/, budget/,
learner/ and experiment/.
"""

from __future__ import annotations

import re
import secrets
from dataclasses import dataclass, field, fields
from typing import Optional

from hydra.core.config_store import ConfigStore
from omegaconf import OmegaConf

from ..envs.config import EnvConfig, finite_in
from ..envs.fused import BACKENDS
from ..envs.sensor_decision_env import credit_error
from ..learners import LEARNERS
from ..learners.dqn import DQNConfig
from ..learners.networks import PRECISIONS, ROBOT_ONLY
from ..senders import SENDERS
from .strategies import STRATEGIES, robots_suffix, strategy_fact, strategy_of



DEFAULT_STRATEGY = STRATEGIES["cjcc"]


@dataclass
class StrategyConfig:
    """The strategy's keys; their values are the strategy's own (config/strategies.py: conf/config.yaml
    reads them from there with ${strategy_fact:...}), recorded so that a run's config says them."""
    name: str = DEFAULT_STRATEGY.name
    channel: str = DEFAULT_STRATEGY.channel
    learn_sensors: bool = DEFAULT_STRATEGY.learn_sensors  # JCC: sensors are DQN agents; NC benchmarks: a fixed sender
    sender: str = DEFAULT_STRATEGY.senders[0]  # the predetermined sender (round 1 of JCC, or the NC benchmark's)
    aloha_p: Optional[float] = None  # ALOHA transmit probability; None means 1/G


@dataclass
class BudgetConfig:
    name: str = "fast"
    robot_episodes: int = 1_500  # N_train^l per robot phase
    sensor_episodes: int = 750  # N_train^g per sensor phase
    # JCC's final robot phase, after the last sensor phase: 0 means robot_episodes (the paper's
    # rounds). Fewer suit a short budget: that robot starts trained and only adapts to the learned
    # sensors.
    final_robot_episodes: int = 0
    n_rounds: int = 2  # N_round
    n_test: int = 2_000  # N_test greedy test episodes
    planner_n_test: int = 0  # test episodes of the oracle planner's reference row; 0 means n_test
    num_envs: int = 32  # grids stepped together by the collector
    frames_per_env: int = 8  # collector batch = num_envs × frames_per_env steps
    # A sensor-phase step is K_p slot-level env calls: more grids and fewer decisions per batch
    # (the same batch size) make fewer, larger calls. 0 means num_envs / frames_per_env.
    sensor_num_envs: int = 0
    sensor_frames_per_env: int = 0
    checkpoint_every: int = 500  # episodes between checkpoints within a phase
    eval_envs: int = 500  # grids used by the evaluation
    # Greedy test episodes after every checkpoint (0: none): the learning curve of N_step and
    # success against episodes and training time (results.json phases[i].curve), on the run's test
    # grids; its time is left out of the training time and it draws from no training generator.
    curve_n_test: int = 0

    def collector_shape(self, group: str) -> tuple[int, int]:
        """(grids, steps per grid) of one collector batch in a `group` phase."""
        if group == "sensors":
            return self.sensor_num_envs or self.num_envs, self.sensor_frames_per_env or self.frames_per_env
        return self.num_envs, self.frames_per_env


@dataclass
class TrainConfig:
    experiment: str = "cjcc_muling"
    seed: int = 0
    device: str = "cpu"
    env: EnvConfig = field(default_factory=EnvConfig)
    strategy: StrategyConfig = field(default_factory=StrategyConfig)
    budget: BudgetConfig = field(default_factory=BudgetConfig)
    robot: DQNConfig = field(default_factory=DQNConfig)
    sensors: DQNConfig = field(default_factory=DQNConfig)
    resume: Optional[str] = None  # a run directory to continue from its last checkpoint
    progress: bool = True  # console progress bar; false (studies, background runs): a line per 5 % of a phase
    figures: bool = True
    threads: int = 0  # torch intra-op threads; 0 keeps torch's default
    # glibc keeps freed memory for reuse instead of faulting it in anew (machine.keep_freed_memory):
    # the same numbers, ~1.5x faster gradient steps on a VM; false: glibc's default, a smaller resident set.
    keep_freed_memory: bool = True
    # The simulator's step: "fused" (C++ loops, CPU only), "torch" (tensor ops, any device) or
    # "auto" (fused on the CPU when it builds). The same trajectories either way, bit for bit.
    env_backend: str = "auto"
    # The Q-networks' arithmetic: "fp32", "bf16" (autocast; parameters and optimizer stay fp32), or
    # "auto": bf16 where the device has native bf16 (machine.native_bf16), else fp32; a run resolves
    # it before it writes config.yaml, so a resume elsewhere keeps the arithmetic it started with.
    precision: str = "fp32"
    # torch.compile the Q-networks (inductor): the same parameters and state dicts, fused kernels
    # (docs/performance.md); the first batches of a process pay the compilation.
    compile: bool = False


def register_configs(schema: type = None) -> None:
    """Registers `schema` (TrainConfig, or the train command's extension of it with the study a run
    belongs to: cppomdp_rl/studies/config.py) as conf/config.yaml's `train_schema`, and the resolvers."""
    cs = ConfigStore.instance()
    cs.store(name="train_schema", node=schema or TrainConfig)
    # learner@robot=<name>: a learner other than DQN, whose config extends DQNConfig (learners/).
    for name, learner in LEARNERS.items():
        if name != "dqn":
            cs.store(group="learner", name=name, node=learner)
    # ${run_id:} ends conf/config.yaml's run and sweep folders: runs started in the same second get
    # folders of their own. Cached per config, as ${now:} is: a sweep's jobs share their sweep folder.
    if not OmegaConf.has_resolver("run_id"):
        OmegaConf.register_new_resolver("run_id", lambda: secrets.token_hex(3), use_cache=True)
    # ${seed0_else:${seed},A,B}: A for seed 0, B for the others (the reproduction's OC runs measure
    # the table's oracle-planner row at seed 0 only, conf/study/reproduce/oc_*.yaml).
    # ${strategy_fact:${strategy.name},channel}: a strategy's channel, learning groups or default sender,
    # written once, in config/strategies.py (conf/config.yaml).
    if not OmegaConf.has_resolver("strategy_fact"):
        OmegaConf.register_new_resolver("strategy_fact", strategy_fact)
    if not OmegaConf.has_resolver("robots_suffix"):  # ${robots_suffix:${env.n_robots}}: a team's run name
        OmegaConf.register_new_resolver("robots_suffix", robots_suffix)
    if not OmegaConf.has_resolver("seed0_else"):
        OmegaConf.register_new_resolver("seed0_else", lambda seed, first, rest: first if int(seed) == 0 else rest)


def to_dataclass(cfg) -> TrainConfig:
    """OmegaConf (Hydra) config → validated `TrainConfig`."""
    if not isinstance(cfg, TrainConfig):
        reject_unknown_keys(cfg)
    obj = OmegaConf.to_object(cfg) if not isinstance(cfg, TrainConfig) else cfg
    return validate(obj)


def unknown_keys(node, prefix: str = "") -> list[str]:
    """The keys of a structured OmegaConf config that its dataclass does not define, nested too.

    Hydra lets `+env.KP=3` append a key to a structured node, and OmegaConf.to_object then sets it as
    a stray attribute that nothing reads or writes: the key would be silently dropped."""
    from omegaconf import DictConfig

    schema = OmegaConf.get_type(node)
    known = {f.name for f in fields(schema)} if schema is not None and hasattr(schema, "__dataclass_fields__") else None
    out = []
    for key in node.keys():
        if known is not None and key not in known:
            out.append(f"{prefix}{key}")
            continue
        child = node._get_node(key)
        if isinstance(child, DictConfig) and not child._is_none() and not child._is_missing():
            out += unknown_keys(child, f"{prefix}{key}.")
    return out


def reject_unknown_keys(cfg) -> None:
    """A ValueError naming the first key the schema does not define, however it was added."""
    extra = unknown_keys(cfg)
    if extra:
        raise ValueError(f"{extra[0]} is not a config key (the schema defines no such key; a key given with "
                         f"'+' is refused like any other misspelt key)" + (f"; also {', '.join(extra[1:])}"
                                                                             if extra[1:] else ""))


MAX_SEED = 2**63 - 1  # torch.manual_seed takes a uint64 (2**64 overflows it); an int64 fits numpy and TensorBoard


def validate(cfg: TrainConfig) -> TrainConfig:
    def need(ok, key, value, allowed):
        if not ok:
            raise ValueError(f"{key}={value!r} is invalid: must be {allowed}")

    s, b = cfg.strategy, cfg.budget
    strategy = strategy_of(cfg)  # first: an unknown strategy.name is named before what it would have set
    need(s.sender in SENDERS, "strategy.sender", s.sender, f"one of {sorted(SENDERS)}")
    strategy.check(cfg)  # channel, learning groups, sender and run name bound to strategy.name
    if s.aloha_p is not None:
        need(finite_in(s.aloha_p, 0, 1), "strategy.aloha_p", s.aloha_p, "in [0, 1] or null")
    if s.learn_sensors:  # (the strategy binds learning sensors to a channel with something to send)
        need(cfg.sensors.network not in ROBOT_ONLY, "sensors.network", cfg.sensors.network,
             f"not one of {ROBOT_ONLY} (robot-only architectures)")
    cfg.env.validate()
    cfg.robot.validate("robot", n_actions=4)
    cfg.sensors.validate("sensors", n_actions=cfg.env.sensor_actions)
    sn = cfg.sensors
    for key, value, default in (("learner", sn.learner, "independent"), ("credit", sn.credit, "window")):
        need(s.learn_sensors or value == default, f"sensors.{key}", value,
             f"{default!r} with strategy.name={s.name!r}, whose sensors do not learn")
    need(cfg.env.n_robots > 1 or cfg.robot.learner == "independent", "robot.learner", cfg.robot.learner,
         "'independent' with one robot (a mixer needs a team: env.n_robots > 1)")
    need(cfg.env.n_robots > 1 or cfg.robot.team_network == "shared", "robot.team_network", cfg.robot.team_network,
         "'shared' with one robot (a network per robot needs a team: env.n_robots > 1)")
    if cfg.env.n_robots > 1:  # what the team env and the robot group's shared network do not (yet) cover
        need(cfg.env_backend != "fused", "env_backend", cfg.env_backend,
             "'auto' or 'torch' with env.n_robots > 1 (several robots run on the tensor step)")
        need(cfg.robot.algorithm == "dqn", "learner@robot", cfg.robot.algorithm, "dqn with env.n_robots > 1")
        for key, off in (("prioritized", False), ("n_steps", 1), ("demo_planner", None), ("atoms", 0),
                         ("reset_every", 0)):
            need(getattr(cfg.robot, key) == off, f"robot.{key}", getattr(cfg.robot, key),
                 f"{off!r} with env.n_robots > 1 (not built for a team of robots)")
    credit = credit_error(sn.credit, cfg.env)  # the check SensorDecisionEnv makes, before any work
    if credit:
        raise ValueError(credit)
    for key in ("robot_episodes", "n_test", "num_envs", "frames_per_env", "checkpoint_every", "eval_envs"):
        need(getattr(b, key) >= 1, f"budget.{key}", getattr(b, key), ">= 1")
    need(b.planner_n_test >= 0, "budget.planner_n_test", b.planner_n_test, ">= 0 (0 means n_test)")
    for key in ("sensor_num_envs", "sensor_frames_per_env"):
        need(getattr(b, key) >= 0, f"budget.{key}", getattr(b, key), ">= 0 (0 means the robot phase's value)")
    need(b.sensor_episodes >= 0, "budget.sensor_episodes", b.sensor_episodes, ">= 0")
    need(b.final_robot_episodes >= 0, "budget.final_robot_episodes", b.final_robot_episodes,
         ">= 0 (0 means robot_episodes)")
    need(b.n_rounds >= 1, "budget.n_rounds", b.n_rounds, ">= 1")
    need(isinstance(cfg.seed, int) and 0 <= cfg.seed <= MAX_SEED, "seed", cfg.seed, "an integer in [0, 2**63-1]")
    check_device(cfg.device)
    need(cfg.threads >= 0, "threads", cfg.threads, ">= 0")
    need(isinstance(cfg.keep_freed_memory, bool), "keep_freed_memory", cfg.keep_freed_memory, "true or false")
    need(cfg.precision in (*PRECISIONS, "auto"), "precision", cfg.precision, f"one of {(*PRECISIONS, 'auto')}")
    need(isinstance(cfg.compile, bool), "compile", cfg.compile, "true or false")
    need(cfg.env_backend in BACKENDS, "env_backend", cfg.env_backend, f"one of {BACKENDS}")
    return cfg


def is_folder_name(value) -> bool:
    """A study's, run's or row's folder name: letters, digits, _ . = -, not starting with a dot or dash."""
    return isinstance(value, str) and re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.=-]*", value) is not None


def check_device(device: str, key: str = "device") -> None:
    """A ValueError naming `key` unless `device` is the CPU or a CUDA device this machine has:
    checked with the config, before anything is written, not at the first tensor."""
    m = re.fullmatch(r"cuda(?::(\d+))?", device)
    if device != "cpu" and m is None:
        raise ValueError(f"{key}={device!r} is invalid: must be 'cpu' or 'cuda[:i]'")
    if m is not None:
        import torch

        count = torch.cuda.device_count() if torch.cuda.is_available() else 0
        if int(m.group(1) or 0) >= count:
            raise ValueError(f"{key}={device!r} is invalid: this machine has {count} CUDA device(s); use device=cpu")
