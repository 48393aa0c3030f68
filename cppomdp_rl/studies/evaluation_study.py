"""Evaluation studies: many evaluations (no training) as one Hydra multirun of the evaluate app.

    python -m cppomdp_rl.cli.evaluate -m +study=belief_planner [hydra/launcher=local_parallel]

An evaluation study is `conf/study/<name>.yaml` with `study.kind: evaluation`: it sets the
evaluation keys every row shares (n_test, seed, ...) and sweeps its variant files,
`conf/study/<name>/<variant>.yaml` (a robot, a sender or a run's learned sender, a label), over
other keys (the task). Each job writes one row, `<results_dir>/<name>/rows/<row>.json`: the
evaluation's config, its labels and its figures. When the sweep ends, `EvaluationStudyCallback`
writes the study's `results.json` (every row, in the sweep's order) and its page
`<page>/<name>.md`, and adds a PROVENANCE.md entry naming the rows it added.

Re-running a study evaluates only what is missing: a row whose recorded config equals the job's
(threads and the study keys aside) is "already done"; one that differs is an error naming the key,
and nothing is overwritten.
"""

from __future__ import annotations

import json
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from ..config import CONF_DIR, is_folder_name
from ..config.keys import EVALUATION_ROW_FREE, flatten
from .compare import differences
from .training_study import Callback, add_provenance
COLUMNS = (("median N_step", "n_step_p50", "{:.0f}"), ("mean", "n_step_mean", "{:.1f}"), ("p95", "n_step_p95", "{:.0f}"),
           ("success", "success_rate", "{:.1%}"), ("tx / comm slot", "transmissions_per_comm_slot", "{:.2f}"),
           ("collisions / comm slot", "collisions_per_comm_slot", "{:.3f}"))


@dataclass
class EvaluationStudyConfig:
    """A row's place in an evaluation study; name None: a plain evaluation."""
    name: Optional[str] = None
    kind: str = "evaluation"  # what tells an evaluation study's yaml from a training study's (conf/study/)
    variant: str = ""  # the variant file's row stem: the row is <task>_drift<drift_power>_<variant>
    information: str = ""  # the row's label: what the robot is told (OC, CC, a learned sender, ...)
    results_dir: str = "experiments/results"  # rows in <results_dir>/<name>/rows/, results.json beside
    page: Optional[str] = "docs/results"  # the study's generated page, <page>/<name>.md; null: none


def _folder_name(value: str, key: str) -> str:
    if not is_folder_name(value):
        raise ValueError(f"{key}={value!r} is invalid: must be a folder name (letters, digits, _ . = -)")
    return value


def row_path(study: EvaluationStudyConfig, task: str, drift_power: float) -> Path:
    name = _folder_name(study.name, "study.name")
    row = f"{task}_drift{drift_power:g}_{_folder_name(study.variant, 'study.variant')}"
    return Path(study.results_dir) / name / "rows" / f"{row}.json"


def compared(ec) -> dict:
    """The flattened evaluation config a row records, less the keys that compute nothing."""
    return {k: v for k, v in flatten(ec).items() if not k.startswith(EVALUATION_ROW_FREE)}


def done(path: Path, ec) -> Optional[dict]:
    """The recorded figures of the row at `path` when it was made with `ec`'s config; None when there
    is none. A ValueError naming the first key that differs, before anything is written."""
    if not path.is_file():
        return None
    recorded = json.loads(path.read_text())
    for key, (value, want) in differences(recorded["config"], compared(ec)).items():
        raise ValueError(f"study {ec.study.name!r}: {path} holds a row with {key}={value!r} (the study: "
                         f"{want!r}); move it aside to evaluate the row again")
    return recorded["figures"]


def write_row(path: Path, ec, labels: dict, figures: dict) -> None:
    """One row, written beside its place and renamed into it: a row on disk is whole."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.writing")
    kept = {k: v for k, v in figures.items() if not k.startswith(("heatmap", "n_step_all"))}
    tmp.write_text(json.dumps({"config": compared(ec), "labels": labels, "figures": kept}, indent=1))
    tmp.rename(path)


def variant_order(name: str) -> list[str]:
    """The variants `conf/study/<name>.yaml` sweeps, in its order (the page's row order)."""
    from omegaconf import OmegaConf

    path = CONF_DIR / "study" / f"{name}.yaml"
    swept = OmegaConf.load(path).hydra.sweeper.params.get(f"+study/{name}", "") if path.is_file() else ""
    return [v.strip() for v in str(swept).split(",") if v.strip()]


def write_table(name: str, out: Path, page: Optional[Path]) -> list[dict]:
    """results.json (every row of `out`/rows, labels and figures) and the page: rows by task, drift and
    the sweep's variant order. Depends only on the row files: the same rows give the same bytes."""
    order = {v: i for i, v in enumerate(variant_order(name))}
    rows = []
    for path in (out / "rows").glob("*.json"):
        r = json.loads(path.read_text())
        rows.append({**r["labels"], **r["figures"], "_config": r["config"]})
    if not rows:
        return rows
    rows.sort(key=lambda r: (r["task"], r["drift_power"], order.get(r["variant"], len(order)), r["variant"]))
    shared = {k: v for k, v in rows[0]["_config"].items() if k in ("n_test", "num_envs", "seed", "run_test_grids")
              and all(r["_config"].get(k) == v for r in rows)}
    if shared.get("run_test_grids"):  # each row played its run's own test grids: `seed` was not used
        shared.pop("seed", None)
    table = [{k: v for k, v in r.items() if k != "_config"} for r in rows]
    (out / "results.json").write_text(json.dumps({**shared, "rows": table}, indent=1) + "\n")
    if page is not None:
        rel = lambda p: Path(os.path.relpath(Path(p).resolve(), page.resolve().parent)).as_posix()  # noqa: E731
        conf = CONF_DIR / "study" / f"{name}.yaml"
        lines = [f"# Study `{name}`", "",
                 f"Generated from the {len(rows)} rows in [`{out.name}/rows/`]({rel(out / 'rows')}) "
                 f"by `python -m cppomdp_rl.cli.evaluate -m +study={name}` ([`conf/study/{name}.yaml`]({rel(conf)})); "
                 + ", ".join(f"{k} {v}" for k, v in shared.items()) + ".", "",
                 "| task | drift power | information | robot | " + " | ".join(c[0] for c in COLUMNS) + " |",
                 "|" + "---|" * (4 + len(COLUMNS))]
        for r in table:
            lines.append(f"| {r['task']} | {r['drift_power']:g} | {r['information']} | {r['robot']} | "
                         + " | ".join(fmt.format(r[key]) for _, key, fmt in COLUMNS) + " |")
        page.parent.mkdir(parents=True, exist_ok=True)
        page.write_text("\n".join(lines) + "\n")
    return table


def rows_on_disk(out: Path) -> set[str]:
    return {p.stem for p in (out / "rows").glob("*.json")}


class EvaluationStudyCallback(Callback):
    """Around an evaluation study's multirun (every launcher): note the rows there, then write the
    table and page, and a PROVENANCE entry for the rows the sweep added."""

    def on_multirun_start(self, config, **kwargs) -> None:
        self.before = rows_on_disk(Path(config.study.results_dir) / config.study.name)

    def on_multirun_end(self, config, **kwargs) -> None:
        s = config.study
        out = Path(s.results_dir) / s.name
        write_table(s.name, out, Path(s.page) / f"{s.name}.md" if s.page else None)
        new = sorted(rows_on_disk(out) - getattr(self, "before", set()))
        if new:
            add_provenance(out, new, "python -m cppomdp_rl.cli.evaluate " + " ".join(sys.argv[1:]), what="rows added")
        print(f"study {s.name}: {len(new)} new row(s) in {out / 'rows'}" + (f"; page {Path(s.page) / (s.name + '.md')}" if s.page else ""))


__all__ = ["EvaluationStudyConfig", "row_path", "done", "write_row", "write_table", "EvaluationStudyCallback"]
