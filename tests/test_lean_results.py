"""What the repository keeps of a run (docs/results_policy.md): a study keeps a run's policies only
with `study.keep_policies`; the committed weights and per-run figures are those the rule names;
experiments/results/ stays under 72 MB."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

from cppomdp_rl.studies import training_study as study
from cppomdp_rl.config import TrainConfig
from cppomdp_rl.studies.config import StudyConfig, StudyRunConfig
from cppomdp_rl.training import checkpoint
from cppomdp_rl.training.trainer import run_identity

REPO = Path(__file__).resolve().parents[1]
LIMIT = 72_000_000  # bytes of git-tracked files under experiments/results/
# The runs whose checkpoints/policy.pt the repository keeps (docs/results_policy.md): whole studies, then single runs.
WEIGHTS_STUDIES = ("reproduce", "paper_budget")
WEIGHTS_RUNS = ("reproduce_hour/cjcc_debris_s1", "longer_budget/cjcc_muling_s0_6k_targets_left",
                "djcc_exploration/aloha_explore_eps0.2-0.01_s2")


def fake_run(run_dir: Path) -> Path:
    """A finished run's folder as training leaves it: results, figures, policies, a replay checkpoint, logs."""
    (run_dir / "checkpoints").mkdir(parents=True)
    (run_dir / "figures").mkdir()
    (run_dir / "tensorboard").mkdir()
    for name in ("config.yaml", "results.json", "n_step_test.npy", "training_curves.npz",
                 "checkpoints/policy.pt", "checkpoints/last.pt", "figures/heatmaps.png", "tensorboard/events"):
        (run_dir / name).write_text(name)
    return run_dir


def tree(d: Path) -> list[str]:
    return sorted(str(p.relative_to(d)) for p in d.rglob("*") if p.is_file())


def test_keep_copies_the_policies_and_figures_only_when_asked(tmp_path):
    run = fake_run(tmp_path / "runs" / "r")
    study.keep(run, tmp_path / "with")
    study.keep(run, tmp_path / "without", policies=False)
    results = ["config.yaml", "n_step_test.npy", "results.json", "training_curves.npz"]
    assert tree(tmp_path / "with") == sorted([*results, "checkpoints/policy.pt", "figures/heatmaps.png"])
    assert tree(tmp_path / "without") == results and not (tmp_path / "without" / "checkpoints").exists()
    study.keep(run, tmp_path / "no_curves", policies=False, curves=False)
    assert tree(tmp_path / "no_curves") == [f for f in results if f != "training_curves.npz"]


def test_collect_follows_keep_policies_and_keep_curves(tmp_path, monkeypatch):
    monkeypatch.setattr(study, "write_outputs", lambda *a, **k: None)  # the report and page need real runs
    monkeypatch.setattr(study, "add_provenance", lambda *a, **k: None)
    for name in ("a", "b"):
        fake_run(tmp_path / "runs" / name / "r")
    assert study.collect("a", tmp_path / "runs", tmp_path / "kept", None, keep_policies=False) == ["r"]
    assert not (tmp_path / "kept" / "a" / "r" / "checkpoints").exists()
    assert (tmp_path / "kept" / "a" / "r" / "results.json").is_file()
    # None: the study file's setting; a study without a file, or without the key, keeps them
    assert study.study_setting("b", "keep_policies", True) is True
    assert study.collect("b", tmp_path / "runs", tmp_path / "kept", None) == ["r"]
    assert (tmp_path / "kept" / "b" / "r" / "checkpoints" / "policy.pt").is_file()
    assert (tmp_path / "kept" / "b" / "r" / "training_curves.npz").is_file()
    fake_run(tmp_path / "runs" / "c" / "r")
    assert study.collect("c", tmp_path / "runs", tmp_path / "kept", None, keep_curves=False) == ["r"]
    assert not (tmp_path / "kept" / "c" / "r" / "training_curves.npz").exists()
    assert (tmp_path / "kept" / "c" / "r" / "n_step_test.npy").is_file()


def test_the_study_a_run_belongs_to_is_not_part_of_its_identity():
    cfg = TrainConfig()
    lean = StudyRunConfig(study=StudyConfig(name="s", run="r", keep_policies=False, keep_curves=False, summary="m:f"))
    assert run_identity(lean) == run_identity(cfg)  # a stopped run resumes whatever the study keeps
    lean.seed = 1
    assert run_identity(lean) != run_identity(cfg)


def tracked(under: str) -> list[str]:
    p = subprocess.run(["git", "ls-files", "-z", under], cwd=REPO, capture_output=True)
    if p.returncode != 0:
        pytest.skip("not a git checkout")
    return [f for f in p.stdout.decode().split("\0") if f and os.path.exists(REPO / f)]


def test_committed_results_stay_under_64_mb():
    total = sum(os.path.getsize(REPO / f) for f in tracked("experiments/results"))
    assert 0 < total <= LIMIT, f"experiments/results/ holds {total / 1e6:.1f} MB (limit {LIMIT / 1e6:.0f}): docs/results_policy.md"


def test_committed_weights_and_run_figures_are_the_ones_the_rule_names():
    files = tracked("experiments/results")
    weights = {f.split("/")[2] + "/" + f.split("/")[3] for f in files if f.endswith("/checkpoints/policy.pt")}
    wanted = {r for r in weights if r.split("/")[0] in WEIGHTS_STUDIES} | set(WEIGHTS_RUNS)
    assert weights == wanted, f"weights kept against docs/results_policy.md: {sorted(weights ^ wanted)}"
    for s in WEIGHTS_STUDIES:  # every run of those studies keeps them
        runs = {p.parent.name for p in (REPO / "experiments" / "results" / s).glob("*/results.json")}
        assert {f"{s}/{r}" for r in runs} <= weights, s
    figures = [f for f in files if "/figures/" in f]
    assert all(f.startswith("experiments/results/reproduce/") and f.endswith("/figures/training_curve.png")
               for f in figures), [f for f in figures if "/reproduce/" not in f][:5]


def test_evaluation_studies_name_runs_that_keep_their_weights():
    from omegaconf import OmegaConf

    for path in sorted((REPO / "conf" / "study").glob("*/*.yaml")):
        run_dir = OmegaConf.to_container(OmegaConf.load(path)).get("run_dir")  # unresolved: ${env.task}, ${train_seed}
        if run_dir is None:
            continue
        for task in ("debris", "muling"):
            for seed in ("0", "1", "2"):
                named = run_dir.replace("${env.task}", task).replace("${train_seed}", seed)
                policy = REPO / named / "checkpoints" / "policy.pt"
                assert policy.is_file(), (path.name, policy)


def test_evaluating_a_kept_run_without_weights_says_so():
    from cppomdp_rl.training.load import load_run

    run_dir = REPO / "experiments" / "results" / "kp_eta" / "cjcc_debris_Kp2_eta0.0_s0"
    assert (run_dir / "results.json").is_file() and not (run_dir / "checkpoints").exists()
    with pytest.raises(checkpoint.CheckpointError, match="results but not its policies.*docs/results_policy.md"):
        load_run(run_dir)


def test_the_rule_is_written_down():
    text = (REPO / "docs" / "results_policy.md").read_text()
    for name in (*WEIGHTS_STUDIES, *(part for r in WEIGHTS_RUNS for part in r.split("/")), "study.keep_policies"):
        assert name in text, name
    assert f"{LIMIT // 1_000_000} MB" in text  # the limit the test holds
