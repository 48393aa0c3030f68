"""What each config key means to a run, in one place: which keys the comparisons leave out and why.

A run's config.yaml records every key. Three questions are asked of it:
- resuming a checkpoint: is this the run that wrote it? (`TRAJECTORY_FREE` are not asked);
- re-running a study: does a finished run agree with the study? (`HOW_RUN` are not asked: the
  evaluation's size is, since it changes the results);
- reporting a sweep: which keys did it vary? (`HOW_RUN` again).
`flatten` turns a config (a dataclass or its dict) into the `section.key` names all of them use.
"""

from __future__ import annotations

from dataclasses import asdict, is_dataclass

# How a run is carried out, not what it computes: the same numbers whatever their values.
HOW_RUN = ("resume", "progress", "threads", "figures", "env_backend", "keep_freed_memory")
# The size of the final test: what the results measure, not the training trajectory.
EVALUATION_SIZE = ("budget.n_test", "budget.planner_n_test", "budget.eval_envs")
# Left out of a checkpoint's identity: a resume may run with other threads or progress bar, or a
# config.yaml's evaluation size edited.
TRAJECTORY_FREE = HOW_RUN + EVALUATION_SIZE
# The keys a command line may give with resume=: a resumed run keeps the config it started with.
RESUME_OVERRIDES = ("threads", "progress", "keep_freed_memory")
# Top-level sections a run's config.yaml may hold that say where the run belongs, not what it is (the
# study that made it: cppomdp_rl/studies/config.py); a run's own config leaves them out.
CONTEXT_SECTIONS = ("study",)

# Keys added to the schema after runs were checkpointed, left out of the identity at these values
# (which keep the old behaviour), so that those checkpoints still resume.
LATER_DEFAULTS = {f"{g}.{k}": v for g in ("robot", "sensors")
                  for k, v in (("learner", "independent"), ("credit", "window"), ("mixing_embed_dim", 32),
                               ("demo_planner", None), ("demo_episodes", 1_000), ("demo_share", 0.25),
                               ("demo_margin", 0.8), ("demo_weight", 1.0), ("demo_pretrain_steps", 0),
                               ("team_network", "shared"), ("lr_end", None), ("atoms", 0), ("v_min", -5.0),
                               ("v_max", 15.0), ("reset_every", 0), ("reset_part", "head"), ("reset_keep", 0.0))}
LATER_DEFAULTS["compile"] = False
LATER_DEFAULTS["budget.curve_n_test"] = 0
LATER_DEFAULTS["budget.final_robot_episodes"] = 0
LATER_DEFAULTS["env.n_robots"] = 1
LATER_DEFAULTS["env.robots_send"] = "never"
LATER_DEFAULTS["env.robot_send_p"] = 0.5
LATER_DEFAULTS["env.delivery"] = "broadcast"
LATER_DEFAULTS["env.chi_move"] = "attempted"
# Keys that a run's identity hashed before they left its config, at the value every run without them
# had: study.summary was part of the run's config until the study section moved out of it.
RETIRED = {"study.summary": None}

# An evaluation study's row (cppomdp_rl/studies/evaluation_study.py): its command's keys that compute nothing.
EVALUATION_ROW_FREE = ("threads", "out", "study")


def flatten(cfg, prefix: str = "") -> dict:
    """`section.key` → value of a config, a dataclass or a (recorded) dict, nested sections too
    (env.link.p): for TensorBoard's hparams, the run's identity, the studies' comparisons and reports."""
    if is_dataclass(cfg):
        cfg = asdict(cfg)
    out = {}
    for k, v in cfg.items():
        if isinstance(v, dict):
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


__all__ = ["HOW_RUN", "EVALUATION_SIZE", "TRAJECTORY_FREE", "RESUME_OVERRIDES", "CONTEXT_SECTIONS",
           "LATER_DEFAULTS", "RETIRED", "EVALUATION_ROW_FREE", "flatten"]
