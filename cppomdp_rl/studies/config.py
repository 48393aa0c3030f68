"""A run's place in a study, and the train command's schema: a run's config plus that place.

`TrainConfig` (cppomdp_rl/config/) says what a run computes; `StudyConfig` says which study made it
and where the study keeps it. The train command's schema, `StudyRunConfig`, holds both, so that
`+study=<name>` fills `study.*` beside the run's keys; a run's identity and its comparisons read the
run's own keys only (config/keys.py).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from typing import Optional

from ..config import TrainConfig, is_folder_name, register_configs as register_schema, to_dataclass as to_run


@dataclass
class StudyConfig:
    """A run's place in a study (cppomdp_rl/studies/training_study.py, conf/study/<name>.yaml); name None: no study."""
    name: Optional[str] = None
    run: str = ""  # the run's folder within the study, set by the study or its variant file
    runs_dir: str = "experiments/runs"  # runs train in <runs_dir>/<name>/<run> (checkpoints, logs)
    results_dir: str = "experiments/results"  # finished runs are kept in <results_dir>/<name>/<run>
    # stopped runs packed without replay buffers (training/carry.py) wait in <stopped_dir>/<name>/<run>
    stopped_dir: str = "experiments/stopped"
    # a kept run keeps its greedy policies (checkpoints/policy.pt); false: results only (docs/results_policy.md)
    keep_policies: bool = True
    # a kept run keeps every training episode's N_step (training_curves.npz: ~90 kB a 100 000-episode
    # phase, 0.5 MB a 500 000-episode sensor phase); false: not (docs/results_policy.md)
    keep_curves: bool = True
    page: Optional[str] = "docs/results"  # the study's generated page, <page>/<name>.md; null: none
    # 'module:function' called with the study's results folder after its page (reproduce: the paper's table)
    summary: Optional[str] = None


@dataclass
class StudyRunConfig(TrainConfig):
    """The train command's config (conf/config.yaml): a run's own keys and the study it belongs to."""
    study: StudyConfig = field(default_factory=StudyConfig)


def validate_study(study: StudyConfig) -> StudyConfig:
    """A ValueError naming the key unless a study's folder names and its summary function are usable."""
    if study.name is None:
        return study
    for key, value, what in (("study.name", study.name, "a folder name (letters, digits, _ . = -)"),
                             ("study.run", study.run, "a folder name (letters, digits, _ . = -), set by the study")):
        if not is_folder_name(value):
            raise ValueError(f"{key}={value!r} is invalid: must be {what}")
    if study.summary is not None and summary_function(study.summary) is None:
        raise ValueError(f"study.summary={study.summary!r} is invalid: must be 'module:function' naming an "
                         "importable function, or null")
    return study


def summary_function(spec: str):
    """The function a study's `summary: 'module:function'` names, or None when it does not import."""
    module, _, name = spec.partition(":")
    try:
        fn = getattr(importlib.import_module(module), name, None) if module and name else None
    except ImportError:
        return None
    return fn if callable(fn) else None


def register_configs() -> None:
    """conf/config.yaml's `train_schema` is `StudyRunConfig` (and the resolvers): what the train command,
    the studies' pages and the benchmarks compose."""
    register_schema(StudyRunConfig)


def to_dataclass(cfg) -> StudyRunConfig:
    """OmegaConf (Hydra) config → validated `StudyRunConfig` (the run's keys and the study's)."""
    out = to_run(cfg)
    if isinstance(out, StudyRunConfig):
        validate_study(out.study)
    return out


__all__ = ["StudyConfig", "StudyRunConfig", "validate_study", "summary_function", "register_configs", "to_dataclass"]
