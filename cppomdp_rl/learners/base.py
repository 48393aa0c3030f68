"""What the trainer asks of a learner, and what a learner's config says about it.

A learner is one file (dqn.py), with its config dataclass (a `LearnerConfig` that names the learner's
class, as BenchMARL's `associated_class`) and a yaml of the same name in conf/learner/; the registry
is learners/__init__.py. The trainer (training/trainer.py) speaks only `Learner`.
"""

from __future__ import annotations

from typing import Any, ClassVar, Optional, Protocol, runtime_checkable


class LearnerConfig:
    """Base of a learner's config dataclass."""

    algorithm: ClassVar[str]  # the learner's name in the registry (learners.LEARNERS)

    @staticmethod
    def associated_class() -> type:
        """The class that learns with this config."""
        raise NotImplementedError

    def validate(self, name: str, n_actions: Optional[int] = None) -> "LearnerConfig":
        """A ValueError naming `<name>.<key>` for a value out of range; with `n_actions`, also the
        checks that depend on the group's action count."""
        raise NotImplementedError


@runtime_checkable
class Learner(Protocol):
    """One agent group's learning (the robot, or the sensors): a greedy and an exploring policy
    (TensorDict modules reading (group, "observation") and writing (group, "action")), fed with
    the collector's batches."""

    group: str
    cfg: LearnerConfig
    greedy: Any  # the greedy policy: what the evaluation, the other group and a checkpoint's policy.pt use
    explore: Any  # the acting policy of its own phases
    demos: Any  # a demonstration buffer the trainer fills before a phase (training/demonstrations.py), or None
    grad_steps: int

    def start_phase(self, round: int) -> None:
        """A phase of this group begins (round 1, 2, ...): what the learner keeps from earlier phases."""

    def start_chunk(self, seed: int) -> None:
        """A chunk of episodes (training/trainer.py) begins: seed what the checkpoint does not hold."""

    def set_progress(self, fraction: float) -> float:
        """The share of the phase done; the exploration rate it gives."""

    def add(self, batch) -> int:
        """Stores a collected batch; the transitions added."""

    def update(self) -> Optional[float]:
        """Learns from what is stored; the mean loss, or None while warming up."""

    def add_demonstrations(self, batch) -> int:
        """Stores a planner's collected batch in `demos`."""

    def pretrain(self, steps: int) -> Optional[float]:
        """Learns from the demonstrations alone; the mean loss."""

    def state_dict(self, with_buffer: bool = True) -> dict:
        """Everything a resume needs (with the replay memory unless `with_buffer` is false)."""

    def load_state_dict(self, state: dict) -> None: ...

    def policy_state_dict(self) -> dict:
        """The greedy policy's weights: a run's checkpoints/policy.pt."""


__all__ = ["Learner", "LearnerConfig"]
