"""The training run: phases from the round scheduler, each a collector → learner (learners/base.py) loop.

A phase is cut into chunks of `budget.checkpoint_every` episodes. Every chunk starts from freshly
reset grids seeded from (seed, phase, chunk) and ends with a checkpoint, so a run resumed from any
checkpoint replays exactly what the uninterrupted run would have done (the state that crosses a
chunk boundary — networks, optimizers, ε, replay buffers, torch's RNG, counters — is all saved).
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
import time
from pathlib import Path

import numpy as np
import torch
from tensordict.nn import TensorDictSequential
from torchrl.collectors import Collector
from torchrl.record.loggers.tensorboard import TensorboardLogger
from tqdm.auto import tqdm

from ..config import TrainConfig, strategy_of
from ..config.keys import LATER_DEFAULTS, RETIRED, TRAJECTORY_FREE, flatten
from ..envs import make_env
from ..envs.sensor_decision_env import SensorDecisionEnv
from ..learners import Learner, make_learner
from ..machine import resolve_precision
from . import checkpoint, demonstrations
from .evaluation import evaluate, evaluation_seed
from .rounds import Phase, phases_of

FORMAT = 2  # 2: the run's identity, the training time so far and a checksum (checkpoint.py)


class Interrupted(RuntimeError):
    pass


class ResumableTensorboardLogger(TensorboardLogger):
    """TorchRL's TensorboardLogger whose SummaryWriter gets `purge_step`.

    A run stopped inside a chunk drops that partial chunk, whose scalars were already written
    past the last checkpoint; the resumed run writes them again. `purge_step` makes TensorBoard
    discard every event at or after it from the earlier writer, so the curves are exactly those
    of an uninterrupted run. TorchRL's logger does not expose the argument, hence the subclass.
    """

    def __init__(self, log_dir: str, purge_step: int | None = None):
        self.purge_step = purge_step
        super().__init__(exp_name="", log_dir=log_dir)

    def _create_experiment(self):
        from torch.utils.tensorboard import SummaryWriter

        return SummaryWriter(log_dir=os.path.join(self.log_dir, self.exp_name), purge_step=self.purge_step)


def run_identity(cfg: TrainConfig) -> dict:
    """What a checkpoint must match to be resumed: experiment, strategy and a hash of every config
    key that fixes the trajectory (a checkpoint copied from another run, or an edited config.yaml):
    the run's own keys (TrainConfig's; not the study it belongs to) less config/keys.py's free ones."""
    ideal = not cfg.env.link.active  # the paper's link: checkpoints from before env.link keep their identity
    own = {k: v for k, v in flatten(cfg).items() if k.split(".", 1)[0] in TrainConfig.__dataclass_fields__}
    fixed = {k: v for k, v in own.items() if k not in TRAJECTORY_FREE and not (ideal and k.startswith("env.link."))
             and not (k in LATER_DEFAULTS and v == LATER_DEFAULTS[k])}
    fixed.update(RETIRED)
    config = hashlib.sha256(json.dumps(fixed, sort_keys=True, default=str).encode()).hexdigest()
    return {"experiment": cfg.experiment, "strategy": cfg.strategy.name, "config_sha256": config}


def check_identity(state: dict, cfg: TrainConfig, path: Path) -> None:
    """A CheckpointError unless the checkpoint at `path` was written by the run `cfg` describes."""
    if state.get("format") != FORMAT:
        raise checkpoint.CheckpointError(
            f"checkpoint {path} has format {state.get('format')!r}, expected {FORMAT}: it was written by an older "
            "version without its run's identity, so it cannot be checked against this run; start the run afresh")
    got, want = state["identity"], run_identity(cfg)
    wrong = [f"{k} {got.get(k)!r} (this run: {v!r})" for k, v in want.items() if got.get(k) != v]
    if wrong:
        raise checkpoint.CheckpointError(f"checkpoint {path} belongs to another run: {', '.join(wrong)}; "
                                         "resume= continues only the run that wrote it, with its own config.yaml")


# A buffer-free copy of the checkpoint at the last phase boundary (a few MB): the newest state a
# stopped run can be carried from without its buffers and still resume exactly (carry.py).
PHASE_START = "phase_start.pt"


def without_buffers(state: dict) -> dict:
    """A checkpoint's state less its replay buffers (the tensors are shared, not copied)."""
    return {**state, "learners": {g: {k: v for k, v in s.items() if k != "buffer"} for g, s in state["learners"].items()}}


def chunk_seed(seed: int, phase: int, chunk: int) -> int:
    return (seed * 1_000_003 + phase * 10_007 + chunk) % (2**31)


class Trainer:
    def __init__(self, cfg: TrainConfig, run_dir: Path):
        self.cfg, self.run_dir = cfg, Path(run_dir)
        self.device = torch.device(cfg.device)
        self.ckpt_dir = self.run_dir / "checkpoints"
        torch.manual_seed(cfg.seed)
        self.strategy = strategy_of(cfg)
        precision = resolve_precision(cfg.precision, cfg.device)  # run_experiment resolved it already
        self.learners = {"robot": make_learner("robot", cfg.robot, cfg.env, self.device, precision, cfg.compile,
                                               demonstrations.capacity(cfg))}
        if cfg.strategy.learn_sensors:
            self.learners["sensors"] = make_learner("sensors", cfg.sensors, cfg.env, self.device, precision,
                                                    cfg.compile)
        self.phases = phases_of(cfg)
        self.phase_index, self.phase_episodes = 0, 0
        self.records = [{"tag": p.tag, "group": p.group, "round": p.round, "episodes": 0, "env_steps": 0,
                         "robot_slots": 0, "grad_steps": 0, "wall_s": 0.0} for p in self.phases]
        self.curves: dict[int, list[int]] = {p.index: [] for p in self.phases}  # N_step of finished episodes
        self.stop_requested = False
        self.logger: ResumableTensorboardLogger | None = None
        # Training time of the work kept so far, across resumes; a stopped run's dropped partial
        # chunk is not in it (it is trained again).
        self.train_wall_s, self._clock = 0.0, None
        self.carried: list[dict] = []  # each time the run was packed without its buffers (carry.py)

    # ------------------------------------------------------------------ state
    def state(self) -> dict:
        return {
            "format": FORMAT,
            "identity": run_identity(self.cfg),
            "train_wall_s": self.train_wall_s,
            "phase_index": self.phase_index,
            "phase_episodes": self.phase_episodes,
            "learners": {g: l.state_dict(with_buffer=True) for g, l in self.learners.items()},
            "torch_rng": torch.get_rng_state(),
            "records": self.records,
            "curves": {str(i): torch.tensor(v, dtype=torch.int16) for i, v in self.curves.items()},
            "carried": self.carried,
        }

    def load(self, state: dict, path: Path | None = None) -> None:
        check_identity(state, self.cfg, path or self.ckpt_dir / "last.pt")
        self.train_wall_s = state["train_wall_s"]
        self.phase_index, self.phase_episodes = state["phase_index"], state["phase_episodes"]
        for g, l in self.learners.items():
            l.load_state_dict(state["learners"][g])
        torch.set_rng_state(state["torch_rng"])
        self.records = state["records"]
        self.curves = {int(i): v.tolist() for i, v in state["curves"].items()}
        self.carried = state.get("carried", [])

    def save(self, phase_start: bool = False) -> Path:
        self._tick()
        path = self.ckpt_dir / "last.pt"
        state = self.state()
        checkpoint.save(path, state)
        if phase_start:  # what `report --pack-from RUNS_DIR --exact` carries when last.pt is inside a phase
            checkpoint.save(self.ckpt_dir / PHASE_START, without_buffers(state))
        return path

    def _tick(self) -> None:
        """Adds the time since the last tick to `train_wall_s`."""
        now = time.perf_counter()
        self.train_wall_s += now - self._clock
        self._clock = now

    # ------------------------------------------------------------------ policies
    def sender_for(self, phase: Phase, seed: int):
        return self.strategy.sender_for(phase, {g: l.greedy for g, l in self.learners.items()}, self.cfg, seed)

    def final_sender(self, seed: int):
        last = self.phases[-1]
        return self.sender_for(last, seed)

    # ------------------------------------------------------------------ loop
    def run(self) -> None:
        # Scalars are logged at step = frames so far; the checkpoint's own step was already written.
        resumed_at = self.global_frames()
        self.logger = ResumableTensorboardLogger(str(self.run_dir / "tensorboard"),
                                                 purge_step=resumed_at + 1 if resumed_at else None)
        previous = {signal.SIGINT: signal.getsignal(signal.SIGINT), signal.SIGTERM: signal.getsignal(signal.SIGTERM)}

        def request_stop(signum, frame):
            self.stop_requested = True

        for s in previous:
            signal.signal(s, request_stop)
        self._clock = time.perf_counter()
        try:
            while self.phase_index < len(self.phases):
                self.run_phase(self.phases[self.phase_index])
                self.phase_index, self.phase_episodes = self.phase_index + 1, 0
                self.save(phase_start=True)
            self._tick()
        finally:
            for s, h in previous.items():
                signal.signal(s, h)

    def global_episodes(self) -> int:
        return sum(r["episodes"] for r in self.records)

    def global_frames(self) -> int:
        """Collector frames so far (robot slots in robot phases, decisions in sensor phases): the
        TensorBoard step, strictly increasing from one batch to the next."""
        return sum(r["env_steps"] for r in self.records)

    def run_phase(self, phase: Phase) -> None:
        cfg, b = self.cfg, self.cfg.budget
        learner = self.learners[phase.group]
        if self.phase_episodes == 0:
            learner.start_phase(phase.round)
            if learner.demos is not None:  # the planner plays first (DQfD), on the training clock
                demonstrations.collect(cfg, learner, self.sender_for, phase, self.records[phase.index])
        bar = tqdm(total=phase.episodes, initial=self.phase_episodes, disable=not cfg.progress, dynamic_ncols=True,
                   desc=f"round {min(phase.round, b.n_rounds)}/{b.n_rounds} {phase.group}"
                   + (" (final)" if phase.round > b.n_rounds else ""))
        rec = self.records[phase.index]
        printed = self.phase_episodes  # the episodes the last progress line reported
        while self.phase_episodes < phase.episodes:
            chunk = self.phase_episodes // b.checkpoint_every
            target = min(b.checkpoint_every * (chunk + 1), phase.episodes)
            t0 = time.perf_counter()
            done_eps = self.run_chunk(phase, learner, chunk, target, bar)
            rec["wall_s"] += time.perf_counter() - t0
            if self.stop_requested and done_eps < target:
                # A part of a chunk cannot be replayed exactly (its grids restart from the chunk's
                # seed on resume), so it is dropped: the last checkpoint stays at a chunk boundary.
                raise Interrupted(f"stopped by a signal; last checkpoint {self.ckpt_dir / 'last.pt'}"
                                  if (self.ckpt_dir / "last.pt").is_file() else
                                  "stopped by a signal before the first checkpoint: nothing to resume")
            self.phase_episodes = done_eps
            if b.curve_n_test:
                self.curve_point(phase, rec)
            self.save()
            # Without the bar (studies, long runs in the background): a line at a checkpoint once 5 % of
            # the phase has passed since the last one, and at the phase's end.
            if not cfg.progress and (done_eps >= phase.episodes or done_eps - printed >= phase.episodes / 20):
                print(self.chunk_line(phase, done_eps - printed), flush=True)
                printed = done_eps
            if self.stop_requested:
                raise Interrupted(f"stopped by a signal; last checkpoint {self.ckpt_dir / 'last.pt'}")
        bar.close()

    def curve_point(self, phase: Phase, rec: dict) -> None:
        """One point of the learning curve: the team's greedy N_step and success on the run's test
        grids after this chunk. Its time does not count as training, and torch's generator is
        forked, so the training trajectory is the one a run without the curve follows."""
        self._tick()
        seed = evaluation_seed(self.cfg.seed)
        with torch.random.fork_rng(devices=[]):
            out = evaluate(self.cfg.env, self.learners["robot"].greedy, self.sender_for(phase, seed),
                           self.cfg.budget.curve_n_test, self.cfg.budget.eval_envs, seed, self.cfg.device,
                           self.cfg.env_backend)
        point = {k: out[k] for k in ("n_step_mean", "n_step_p50", "success_rate")}
        rec.setdefault("curve", []).append({
            "episodes": self.phase_episodes, "train_wall_s": self.train_wall_s, "phase_wall_s": rec["wall_s"], **point})
        if self.logger is not None:  # beside the ε-greedy training figures: what the test will see
            for k, v in point.items():
                self.logger.log_scalar(f"{phase.tag}/greedy_{k}", float(v), step=self.global_frames())
        self._clock = time.perf_counter()

    def chunk_line(self, phase: Phase, new_episodes: int) -> str:
        """Where a phase stands after a checkpoint: episodes, wall time, the rest at the phase's rate
        so far, and the mean N_step of the chunk's training episodes."""
        wall, done = self.records[phase.index]["wall_s"], self.phase_episodes
        n_step = self.curves[phase.index][-new_episodes:] if new_episodes > 0 else []
        mean = f"; N_step mean {sum(n_step) / len(n_step):.1f}" if n_step else ""
        rest = (f", about {wall / done * (phase.episodes - done) / 60:.0f} min left" if done < phase.episodes
                else ", phase done")
        return f"{phase.tag}: {done} / {phase.episodes} episodes, {wall / 60:.1f} min{rest}{mean}"

    def run_chunk(self, phase: Phase, learner: Learner, chunk: int, target: int, bar) -> int:
        cfg, b = self.cfg, self.cfg.budget
        seed = chunk_seed(cfg.seed, phase.index, chunk)
        learner.start_chunk(seed)
        num_envs, frames_per_env = b.collector_shape(phase.group)
        env = make_env(cfg.env, num_envs=num_envs, device=self.device, seed=seed, backend=cfg.env_backend)
        if phase.group == "robot":
            policy = TensorDictSequential(learner.explore, self.sender_for(phase, seed))
            run_env = env
        else:
            run_env = SensorDecisionEnv(env, self.learners["robot"].greedy, credit=cfg.sensors.credit)
            policy = learner.explore
        # The Q-policies are stateless: no InitTracker (or other policy transform) is needed.
        collector = Collector(run_env, policy, frames_per_batch=num_envs * frames_per_env, total_frames=-1,
                              device=self.device, auto_register_policy_transforms=False)
        rec = self.records[phase.index]
        episodes = self.phase_episodes
        try:
            for batch in collector:
                done = batch.get(("next", "done")).squeeze(-1)
                ep = batch.get(("next", "episode"))[done]
                n_new = int(done.sum())
                learner.add(batch)
                loss = learner.update()
                episodes += n_new
                eps = learner.set_progress(episodes / phase.episodes)
                rec["env_steps"] += batch.numel()
                rec["robot_slots"] += batch.numel() if phase.group == "robot" else 0
                rec["episodes"] += n_new
                rec["grad_steps"] = learner.grad_steps
                self.log_batch(phase, ep, loss, eps, batch)
                bar.update(n_new)
                if n_new:
                    bar.set_postfix(N_step=f"{ep.get('n_step').float().mean().item():.1f}", eps=f"{eps:.2f}")
                if episodes >= target or self.stop_requested:
                    break
        finally:
            collector.shutdown()
        if phase.group == "sensors":
            rec["robot_slots"] += run_env.slots
        return episodes

    def log_batch(self, phase: Phase, ep, loss, eps, batch) -> None:
        step = self.global_frames()
        tag = phase.tag
        lg = self.logger
        lg.log_scalar("train/episodes", self.global_episodes(), step=step)
        if loss is not None:
            lg.log_scalar(f"{tag}/loss", loss, step=step)
        lg.log_scalar(f"{tag}/epsilon", eps, step=step)
        n = ep.get("n_step").reshape(-1).float()
        if n.numel() == 0:
            return
        self.curves[phase.index].extend(n.to(torch.int16).tolist())
        q = torch.quantile(n, torch.tensor([0.25, 0.5, 0.75]))
        comm = torch.ceil(n / self.cfg.env.K_p).sum().clamp(min=1)
        scalars = {
            "episode_return": ep.get("return").float().mean(), "n_step_mean": n.mean(), "n_step_median": q[1],
            "n_step_p25": q[0], "n_step_p75": q[2], "success_rate": ep.get("success").float().mean(),
            "transmissions_per_comm_slot": ep.get("transmissions").float().sum() / comm,
            "collisions_per_comm_slot": ep.get("collisions").float().sum() / comm,
        }
        if "lost" in ep.keys():  # a lossy or delayed link (env.link): its share of the channel's deliveries
            sent = ep.get("deliveries").float().sum().clamp(min=1)
            scalars["link_loss_rate"] = ep.get("lost").float().sum() / sent
            scalars["link_delayed_rate"] = ep.get("delayed").float().sum() / sent
        for k, v in scalars.items():
            lg.log_scalar(f"{tag}/{k}", float(v), step=step)
        lg.log_scalar("train/n_step_mean", float(n.mean()), step=step)

    def hparams(self) -> dict:
        out = {}
        for k, v in flatten(self.cfg).items():
            out[k] = v if isinstance(v, (int, float, str, bool)) else str(v)
        return out


def curve(values: list[int], window: int) -> dict:
    """Mean and 25th/75th percentiles of N_step over consecutive windows of episodes (Fig. 5)."""
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return {"episode": [], "mean": [], "p25": [], "p75": []}
    window = max(1, min(window, v.size))
    n = v.size // window
    w = v[: n * window].reshape(n, window)
    return {"episode": ((np.arange(n) + 1) * window).tolist(), "mean": w.mean(1).tolist(),
            "p25": np.percentile(w, 25, axis=1).tolist(), "p75": np.percentile(w, 75, axis=1).tolist()}


__all__ = ["Trainer", "Interrupted", "curve"]
