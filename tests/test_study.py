"""Studies (cppomdp_rl/studies/training_study.py): one command runs, keeps and reports; a re-run trains nothing;
every committed study page is what `report` generates from the committed runs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from _pipeline import cli, compose_cfg, tree_digest

from cppomdp_rl.studies.training_study import disagreement, plan, study_setting
from cppomdp_rl.studies.page import robot_sending_cells, study_page

REPO = Path(__file__).resolve().parent.parent
STUDIES = sorted(p.stem for p in (REPO / "conf" / "study").glob("*.yaml")  # training studies (evaluation
                 if "kind: evaluation" not in p.read_text())             # ones: test_evaluation_study.py)
SMOKE = ("budget=smoke", "+study/kp_eta=cjcc", "env.K_p=2", "study.runs_dir=runs",
         "study.results_dir=results", "study.page=pages")


study_cfg = compose_cfg  # the validated config `python -m cppomdp_rl <overrides>` runs


@pytest.mark.e2e
def test_kp_eta_smoke_study_end_to_end_then_trains_nothing(tmp_path):
    p = cli("-m", "+study=kp_eta", *SMOKE, cwd=tmp_path, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    run = "cjcc_debris_Kp2_eta0.0_s0"
    kept = tmp_path / "results" / "kp_eta" / run
    assert (tmp_path / "runs" / "kp_eta" / run / "checkpoints" / "last.pt").is_file()  # trained there
    assert sorted(f.name for f in kept.iterdir()) == ["checkpoints", "config.yaml", "figures", "n_step_test.npy",
                                                      "results.json", "training_curves.npz"]
    assert [f.name for f in (kept / "checkpoints").iterdir()] == ["policy.pt"]  # no replay buffers
    page = (tmp_path / "pages" / "kp_eta.md").read_text()
    assert f"| {run} | cjcc_debris |" in page and "`env.K_p=2`" in page
    assert "| block repeats |" in page  # the centralized sender's repeats, a column where runs have them
    assert page == study_page("kp_eta", tmp_path / "results" / "kp_eta", tmp_path / "pages" / "kp_eta.md")

    # Kept again from its training folder by `report --keep-from` (a study still running elsewhere),
    # into report's default folders: the same files, and a PROVENANCE entry naming that command.
    p = cli("--study", "kp_eta", "--keep-from", "runs", cwd=tmp_path, module="cppomdp_rl.cli.report")
    assert p.returncode == 0, p.stderr[-3000:]
    again = tmp_path / "experiments" / "results" / "kp_eta"
    assert tree_digest(again / run) == tree_digest(kept)
    assert (tmp_path / "docs" / "results" / "kp_eta.md").is_file()
    assert "report --study kp_eta --keep-from runs`" in (again / "PROVENANCE.md").read_text()
    p = cli("--study", "kp_eta", "--keep-from", "nowhere", cwd=tmp_path, module="cppomdp_rl.cli.report")
    assert p.returncode == 2 and "--keep-from nowhere: needs --study NAME and a folder nowhere/<NAME>/" in p.stderr
    p = cli("--study", "kp_eta", "--exact", cwd=tmp_path, module="cppomdp_rl.cli.report")
    assert p.returncode == 2 and "--exact goes with --pack-from RUNS_DIR" in p.stderr

    # Again, with no training folder left (a fresh clone holds only the kept runs): nothing trains.
    before = tree_digest(tmp_path / "results")
    p = cli("-m", "+study=kp_eta", *SMOKE, "study.runs_dir=elsewhere", cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    assert f"kp_eta/{run}: already done" in p.stdout
    assert not (tmp_path / "elsewhere" / "kp_eta" / run).exists()
    assert tree_digest(tmp_path / "results") == before

    # The same run name with another config is refused, naming the key; nothing is overwritten.
    p = cli("-m", "+study=kp_eta", *SMOKE, "budget.robot_episodes=32", cwd=tmp_path)
    assert p.returncode == 2
    assert "budget.robot_episodes=16 (the study: 32)" in p.stderr and f"results/kp_eta/{run} holds" in p.stderr
    assert tree_digest(tmp_path / "results") == before


def test_plan_resumes_after_a_checkpoint_and_sets_aside_a_run_without_one(tmp_path):
    cfg = study_cfg("+study=kp_eta", *SMOKE[:3], f"study.results_dir={tmp_path / 'kept'}")
    run_dir = tmp_path / "runs" / cfg.study.run
    assert plan(cfg, run_dir) == ("fresh", run_dir)
    (run_dir / "tensorboard").mkdir(parents=True)  # stopped before its first checkpoint
    assert plan(cfg, run_dir) == ("fresh", run_dir)
    assert not run_dir.exists() and len(list((tmp_path / "runs").glob(f"{cfg.study.run}.incomplete-*"))) == 1
    (run_dir / "checkpoints").mkdir(parents=True)
    (run_dir / "checkpoints" / "last.pt").write_bytes(b"")
    assert plan(cfg, run_dir) == ("resume", run_dir)
    (run_dir / "config.yaml").write_text("env:\n  eta: 2.0\n")  # a stopped run of another config
    with pytest.raises(ValueError, match=r"env.eta=2.0 \(the study: 0.0\)"):
        plan(cfg, run_dir)


def test_disagreement_ignores_keys_the_record_lacks_and_keys_that_compute_nothing():
    cfg = study_cfg("+study=learner_study", "+study/learner_study=oc_eps05")
    recorded = {"robot": {"eps_end": 0.05, "eps_fraction": 0.5}, "threads": 7, "study": {"run": "x"}}
    assert disagreement(recorded, cfg) is None
    assert disagreement({"robot": {"eps_end": 0.1}}, cfg) == "robot.eps_end=0.1 (the study: 0.05)"


def sweep_params(study: str) -> dict:
    from omegaconf import OmegaConf

    return dict(OmegaConf.load(REPO / "conf" / "study" / f"{study}.yaml").hydra.sweeper.params)


def variant_group(study: str):
    """The folder of variant files a study sweeps (`+study/<group>`: its own, or another study's, as
    paper_budget sweeps the reproduction's), or None."""
    keys = [k for k in sweep_params(study) if k.startswith("+study/")]
    return keys[0].split("/", 1)[1] if keys else None


def one_run_per_variant(study: str) -> bool:
    """A study of unrelated runs sweeps its variant files (glob); a cartesian one may sweep them
    beside other keys (djcc_team: learner variants × experiments × seeds)."""
    return str(sweep_params(study).get(f"+study/{variant_group(study)}", "")).startswith("glob(")


def test_robot_sending_cells_average_the_robots_and_dash_what_is_unknown():
    ev = {"robot_transmissions_mean": [1.0, 2.0], "robot_deliveries_mean": [0.5, 0.25],
          "robot_send_rate_with_news": [0.1, 0.3], "robot_send_rate_without_news": [0.05, None]}
    assert robot_sending_cells(ev) == "1.50 (0.38) | 20.0% / — | "
    assert robot_sending_cells({}) == "— | — | "  # a run whose robots do not send


@pytest.mark.parametrize("study", [s for s in STUDIES if (REPO / "conf" / "study" / s).is_dir()])
def test_every_variant_composes_validates_and_is_named_by_its_file(study):
    runs = set()
    for variant in sorted((REPO / "conf" / "study" / study).glob("*.yaml")):
        swept = str(sweep_params(study).get("+experiment", ""))
        extra = [f"+experiment={swept.split(',')[0]}"] if swept else []  # the sweep's first experiment
        cfg = study_cfg(f"+study={study}", f"+study/{study}={variant.stem}", *extra)
        assert cfg.study.name == study
        if one_run_per_variant(study):
            assert cfg.study.run == variant.stem
        runs.add(cfg.study.run)
    assert len(runs) == len(list((REPO / "conf" / "study" / study).glob("*.yaml")))  # a folder each


@pytest.mark.results
@pytest.mark.parametrize("study", [s for s in STUDIES if (REPO / "experiments" / "results" / s).is_dir()])
def test_committed_study_page_is_what_report_generates(study):
    root, page = REPO / "experiments" / "results" / study, REPO / "docs" / "results" / f"{study}.md"
    assert page.read_text() == study_page(study, root, page), \
        f"{page} is stale: run `python -m cppomdp_rl.cli.report --study {study}`"
    runs = {p.parent.name for p in root.glob("*/results.json")}
    group = variant_group(study)
    variants = {v.stem for v in (REPO / "conf" / "study" / group).glob("*.yaml")} if group else set()
    per_variant = bool(variants) and one_run_per_variant(study)
    if per_variant:  # each kept run is one of the study's variants, and each variant is kept
        assert runs == variants
    for name in runs:
        recorded = json.loads((root / name / "results.json").read_text())["config"]
        if per_variant:
            cfg = study_cfg(f"+study={study}", f"+study/{study}={name}")
        else:  # the sweep's job that has this run's folder
            swept = "+experiment" in sweep_params(study)  # or a variant file names the experiment
            over = [*([f"+experiment={recorded['experiment']}"] if swept else []), *sweep_overrides(study, recorded)]
            jobs = [study_cfg(f"+study={study}", *over, *options, *([f"+study/{group}={v}"] if v else []))
                    for v in (sorted(variants) or [None]) for options in group_options(study)]
            named = [c for c in jobs if c.study.run == name]
            assert len(named) == 1, f"{study}/{name}: no job of the sweep, or several, would write this run"
            cfg = named[0]
        assert disagreement(recorded, cfg) is None, f"{study}/{name}: a re-run would not skip it"


def sweep_overrides(study: str, recorded: dict) -> list[str]:
    """The recorded values of the keys a cartesian study sweeps (its hydra.sweeper.params), and the seed."""
    from cppomdp_rl.config.keys import flatten

    flat = flatten(recorded)
    return [f"{k}={flat[k]}" for k in sweep_params(study) if not k.startswith("+") and k != "seed"
            and not is_group(k)] + [f"seed={recorded['seed']}"]


def is_group(key: str) -> bool:
    """A swept config group (conf/<group>/), also one placed at a package (learner@robot)."""
    return (REPO / "conf" / key.split("@", 1)[0]).is_dir()


def group_options(study: str) -> list[list[str]]:
    """Every combination of the config groups a study sweeps (the link study's `link`), as overrides."""
    import itertools

    groups = {k: str(v).split(",") for k, v in sweep_params(study).items() if is_group(k)}
    return [[f"{k}={v}" for k, v in zip(groups, combo)] for combo in itertools.product(*groups.values())]


def first_job(study: str) -> list[str]:
    """Overrides that pin each key a study sweeps to its first value (a glob: its first variant file)."""
    out = []
    for key, values in sweep_params(study).items():
        values = str(values)
        if values.startswith("glob("):
            values = sorted(p.stem for p in (REPO / "conf" / "study" / key.split("/", 1)[1]).glob("*.yaml"))[0]
        out.append(f"{key}={values.split(',')[0]}")
    return out


@pytest.mark.e2e
@pytest.mark.parametrize("study", [s for s in STUDIES if s not in ("kp_eta", "reproduce")])  # those two: above,
def test_each_study_runs_its_first_job_end_to_end_at_the_smoke_budget(tmp_path, study):  # and test_reproduce.py
    p = cli("-m", f"+study={study}", *first_job(study), "budget=smoke", "budget.robot_episodes=16",
            "budget.sensor_episodes=16", "budget.n_test=16", "budget.curve_n_test=16", "robot.demo_episodes=8",
            "study.runs_dir=runs", "study.results_dir=results", "study.page=pages", cwd=tmp_path, timeout=900)
    assert p.returncode == 0, p.stderr[-3000:]
    kept = [d for d in (tmp_path / "results" / study).iterdir() if (d / "results.json").is_file()]
    weights = study_setting(study, "keep_policies", True)  # docs/results_policy.md
    assert len(kept) == 1 and (kept[0] / "checkpoints" / "policy.pt").is_file() == weights, kept
    assert (tmp_path / "pages" / f"{study}.md").is_file()
    assert f"runs kept by this call: {kept[0].name}" in (tmp_path / "results" / study / "PROVENANCE.md").read_text()
