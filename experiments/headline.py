"""The headline table: per setting, the paper's median, this repo's learned robot at each committed
reproduction's budget, and the belief planner with the same information.

    python experiments/headline.py [--check]

Reads only committed files: experiments/results/reproduce_hour2/*/ (budget=hour2, `make reproduce`),
experiments/results/reproduce_hour/*/ (budget=hour, the paper's DQN in the hour),
experiments/results/reproduce/*/ (budget=laptop), experiments/results/paper_budget/*/
(budget=paper) and experiments/results/belief_planner/results.json. Writes docs/results/headline.md
(every column) and into README.md, between the `<!-- headline:start -->` and
`<!-- headline:end -->` markers, the same table without the columns README_LEAVES_OUT names; and
Table II's and `make reproduce`'s targets, each judged on the committed runs, between
`<!-- targets:start -->` and `<!-- targets:end -->`. The page also holds the buoys' learners on DJCC
at the laptop budget (team_table: experiments/results/djcc_team/, the independent baselines of
reproduce/ and djcc_exploration/). With
--check it writes nothing and exits 1 if either file differs from what it would write.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from cppomdp_rl.studies.reproduction import PAPER_MEDIAN  # Fig. 6 as the paper's text reports it
from cppomdp_rl.studies.reproduction import STRATEGIES, TASKS  # the paper's order, the registries' names

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
RESULTS = HERE / "results"
# The belief planner's row with each strategy's information (belief_planner/results.json, drift 2).
# CJCC: beside the learned laptop-budget senders; DJCC: its round-1 sender (ALOHA).
BELIEF_INFO = {"oc": "OC", "cc": "CC", "rc": "RC", "djcc": "DJCC round 1 (ALOHA)", "cjcc": "CJCC sender"}
START, END = "<!-- headline:start -->", "<!-- headline:end -->"
TARGETS_START, TARGETS_END = "<!-- targets:start -->", "<!-- targets:end -->"
# Where the laptop-budget DJCC runs of each buoy learner live: (study, setting glob for kept_runs). The paper's
# independent learners with uniform ε come from the reproduction; with ALOHA-weighted exploration
# from djcc_exploration (debris, 2 000 test episodes each); VDN, QMIX and the difference credit from
# djcc_team.
TEAM_SOURCES = (("reproduce", "djcc_*"), ("djcc_exploration", "aloha_explore_eps0.2-0.01"), ("djcc_team", "djcc_*"))
# (column, the study whose kept runs fill it, the command that trains them)
BUDGETS = (("hour2 budget", "reproduce_hour2", "`make reproduce`"),
           ("hour budget", "reproduce_hour", "`+study=reproduce_hour`"),
           ("laptop budget", "reproduce", "`+study=reproduce`"),
           ("Table II budget", "paper_budget", "`+study=paper_budget`"))
README_LEAVES_OUT = ("hour budget", "laptop budget",)  # README's table: within its size; docs/results/headline.md has all


def kept_runs(runs: Path, setting: str) -> list[Path]:
    """Every seed's folder of `setting` in a study's results that holds a finished run."""
    return sorted(d for d in runs.glob(f"{setting}_s*") if (d / "results.json").is_file())


def result(run: Path) -> dict:
    return json.loads((run / "results.json").read_text())


def learned(runs: Path, setting: str) -> str:
    """'median [p5–p95], success' over the pooled test episodes of every seed of `setting`."""
    dirs = kept_runs(runs, setting)
    return learned_dirs(dirs) if dirs else "not trained yet"


def pooled(dirs: list[Path]) -> tuple[float, float, float, float]:
    """(p5, median, p95, success) over the pooled test episodes of these runs."""
    n = np.concatenate([np.load(d / "n_step_test.npy") for d in dirs]).astype(float)
    results = [result(d) for d in dirs]
    w = [r["evaluation"]["episodes"] if "episodes" in r["evaluation"] else r["config"]["budget"]["n_test"]
         for r in results]
    success = sum(r["evaluation"]["success_rate"] * k for r, k in zip(results, w)) / sum(w)
    p5, p50, p95 = np.percentile(n, [5, 50, 95])
    return p5, p50, p95, success


def learned_dirs(dirs: list[Path], seeds: str = ", {} seeds") -> str:
    """'median [p5–p95], success' over the pooled test episodes of these runs, then `seeds` filled with
    their count where there are several."""
    p5, p50, p95, success = pooled(dirs)
    return f"{p50:.0f} [{p5:.0f}–{p95:.0f}], {success:.1%}" + (seeds.format(len(dirs)) if len(dirs) > 1 else "")


def belief(rows: list[dict], task: str, strategy: str) -> str:
    info = BELIEF_INFO[strategy]
    hits = [r for r in rows if r["task"] == task and r["drift_power"] == 2.0 and r["robot"] == "belief"
            and r["information"].startswith(info)]
    if not hits:
        return "–"
    med = sorted(int(r["n_step_p50"]) for r in hits)
    succ = [r["success_rate"] for r in hits]
    if len(hits) == 1:
        r = hits[0]
        cell = f"{r['n_step_p50']:.0f} [{r['n_step_p5']:.0f}–{r['n_step_p95']:.0f}], {r['success_rate']:.1%}"
    else:  # one row per learned sender: the range over senders
        cell = f"{med[0]}–{med[-1]}, {min(succ):.0%}–{max(succ):.0%} ({len(hits)} senders)"
    return cell + (" (ALOHA)" if strategy == "djcc" else "")


def table(leave_out: tuple[str, ...] = ()) -> str:
    bp = json.loads((RESULTS / "belief_planner" / "results.json").read_text())["rows"]
    budgets = [b for b in BUDGETS if b[0] not in leave_out]
    lines = [
        "N_step of the greedy test episodes: median [5th–95th percentile], success (finished before "
        "K = 100), seeds pooled. "
        + "; ".join(f"{col[0].upper()}{col[1:]}: {cmd}" for col, _, cmd in budgets)
        + "; belief planner: `cppomdp_rl.cli.evaluate -m +study=belief_planner`.",
        "",
        "| task | setting | paper median | " + " | ".join(col for col, _, _ in budgets)
        + " | belief planner, same information |",
        "|---|---|---|" + "---|" * len(budgets) + "---|",
    ]
    for task in TASKS:
        for s in STRATEGIES:
            setting = f"{s}_{task}"
            cells = [learned(RESULTS / study, setting) for _, study, _ in budgets]
            lines.append(f"| {task} | {s.upper()} | {PAPER_MEDIAN[(task, s)]} | " + " | ".join(cells)
                         + f" | {belief(bp, task, s)} |")
    return "\n".join(lines) + "\n"


def percent(values) -> str:
    return " / ".join(f"{100 * v:.1f}" for v in values) + " %"


def paper_order(oc, cjcc, djcc, cc, rc) -> bool:
    """The paper's ordering of medians, OC ≤ CJCC ≤ DJCC < CC < RC."""
    return oc <= cjcc <= djcc < cc < rc


def verdict(met: bool, missed: str = "**missed**") -> str:
    return "met" if met else missed


def targets_table() -> str:
    """Table II's targets (acceptance of the Table II study), each with what the committed runs
    measure and whether it is met; a target is judged only once every setting it names is trained."""
    paper, hour = RESULTS / "paper_budget", RESULTS / "reproduce_hour2"  # hour: `make reproduce`
    stats = {(t, s): pooled(dirs) for t in TASKS for s in STRATEGIES if (dirs := kept_runs(paper, f"{s}_{t}"))}
    missing = [f"{s}_{t}" for t in TASKS for s in STRATEGIES if (t, s) not in stats]
    if missing:
        return f"Table II's targets: judged once every setting is trained ({', '.join(missing)} not yet).\n"
    med = {k: v[1] for k, v in stats.items()}

    oracle = np.median([result(d)["oracle_planner"]["n_step_p50"] for d in kept_runs(paper, "oc_muling")])
    rows = [("OC median: muling ≤ 22, debris ≤ 30", f"{med['muling', 'oc']:.0f} (oracle planner {oracle:.0f}), "
             f"{med['debris', 'oc']:.0f}", "met" if med["muling", "oc"] <= 22 and med["debris", "oc"] <= 30 else
             "**missed**: " + ", ".join(t for t, lim in (("muling", 22), ("debris", 30)) if med[t, "oc"] > lim))]
    partial = ("cjcc", "djcc", "cc", "rc")
    success = [stats["muling", s][3] for s in partial]
    bp = json.loads((RESULTS / "belief_planner" / "results.json").read_text())["rows"]
    planner = [r["success_rate"] for s in ("cc", "rc") for r in bp if r["task"] == "muling" and r["robot"] == "belief"
               and r["drift_power"] == 2.0 and r["information"].startswith(BELIEF_INFO[s])]
    # the same benchmarks with the count of targets left in the robot's observation (a departure)
    counted = [kept_runs(RESULTS / "paper_targets_left", f"{s}_muling") for s in ("cc", "rc")]
    besides = ([f"belief planner on CC / RC: {percent(planner)}"] if len(planner) == 2 else []) + (
        [f"with the count of targets left: {percent(pooled(d)[3] for d in counted)}"] if all(counted) else [])
    short = [s.upper() for s, v in zip(partial, success) if v < 0.9]
    rows.append(("muling success ≥ 90 %: CJCC / DJCC / CC / RC", percent(success)
                 + (f" ({'; '.join(besides)})" if besides else ""),
                 verdict(not short, "**missed**: " + ", ".join(short))))
    for task in TASKS:
        chain = [med[task, s] for s in STRATEGIES]
        holds = paper_order(*chain)
        measured, missed = " / ".join(f"{m:.0f}" for m in chain), "**missed**"
        team = kept_runs(RESULTS / "djcc_team_paper", f"djcc_{task}_*")
        if team:  # the same setting with centralised (QMIX + ALOHA) buoys in DJCC's place
            qmix = pooled(team)[1]
            measured += f" (QMIX buoys: DJCC {qmix:.0f})"
            if not holds and paper_order(*chain[:2], qmix, *chain[3:]):
                missed = "**missed**; met with QMIX buoys"
        rows.append((f"{task}: OC ≤ CJCC ≤ DJCC < CC < RC", measured, verdict(holds, missed)))
    minutes = {s: [result(d)["train_wall_s"] / 60 for t in TASKS for d in kept_runs(paper, f"{s}_{t}")]
               for s in STRATEGIES}
    jcc, bench = minutes["cjcc"] + minutes["djcc"], minutes["oc"] + minutes["cc"] + minutes["rc"]
    rows.append(("train ≤ 60 min a JCC setting, ≤ 8 min a benchmark",
                 f"JCC {min(jcc):.0f}–{max(jcc):.0f}, benchmarks {min(bench):.0f}–{max(bench):.0f} min "
                 "(one thread, two runs at a time)", verdict(max(jcc) <= 60 and max(bench) <= 8)))
    rows += reproduce_rows(hour, partial)
    lines = ["Table II's and `make reproduce`'s targets on the committed runs (medians OC / CJCC / DJCC / CC / RC); "
             "what was tried: [findings](docs/findings.md#what-does-table-iis-budget-change), "
             "[performance](docs/performance.md).", "", "| target | measured | |", "|---|---|---|"]
    return "\n".join(lines + [f"| {t} | {m} | {v} |" for t, m, v in rows]) + "\n"


def reproduce_rows(hour: Path, partial: tuple[str, ...]) -> list[tuple[str, str, str]]:
    """`make reproduce`'s targets (the one-hour budget's), judged once all ten settings are kept: its time
    on two cores (the runs' train + evaluation seconds over two), the partial-information muling
    success, CJCC muling's median, the paper's order on each task."""
    runs = {(t, s): kept_runs(hour, f"{s}_{t}") for t in TASKS for s in STRATEGIES}
    if not all(runs.values()):
        return []
    stats = {k: pooled(v) for k, v in runs.items()}
    core_min = sum(r["train_wall_s"] + r["eval_wall_s"] for d in runs.values() for r in map(result, d)) / 60
    success = [stats["muling", s][3] for s in partial]
    short = [s.upper() for s, v in zip(partial, success) if v < 0.5]
    rows = [("`make reproduce` ≤ 60 min on 2 cores", f"{core_min:.0f} core-min: {core_min / 2:.0f} min",
             verdict(core_min / 2 <= 60)),
            ("`make reproduce`: muling success ≥ 50 %: CJCC / DJCC / CC / RC", percent(success),
             verdict(not short, "**missed**: " + ", ".join(short))),
            ("`make reproduce`: CJCC muling median ≤ 40", f"{stats['muling', 'cjcc'][1]:.0f}",
             verdict(stats["muling", "cjcc"][1] <= 40))]
    for task in TASKS:
        chain = [stats[task, s][1] for s in STRATEGIES]
        rows.append((f"`make reproduce`, {task}: OC ≤ CJCC ≤ DJCC < CC < RC", " / ".join(f"{m:.0f}" for m in chain),
                     verdict(paper_order(*chain))))
    return rows


TEAM_ORDER = ("independent", "VDN", "QMIX", "difference")
TEAM_SEEDS = 3  # the study's seeds per variant; a cell with another count says how many


def team_variant(config: dict) -> tuple[str, str]:
    """(learner, exploration) of a DJCC run's buoys; the difference credit is named as the learner
    (its runs are independent learners); runs older than these keys: the paper's learner."""
    s = config["sensors"]
    learner = {"vdn": "VDN", "qmix": "QMIX"}.get(s.get("learner"), "independent")
    if s.get("credit") == "difference":
        learner = "difference" if learner == "independent" else f"{learner} + difference"
    return learner, "ε uniform" if s.get("explore_probs") is None else "ALOHA"


def laptop_median(setting: str) -> str:
    dirs = sorted((RESULTS / "reproduce").glob(f"{setting}_s?"))
    return f"{np.median(np.concatenate([np.load(d / 'n_step_test.npy') for d in dirs])):.0f}" if dirs else "–"


def team_table() -> str:
    """One row per buoy learner (or credit) × exploration at the laptop budget, per task: transmissions /
    collisions per communication slot (mean over seeds), pooled N_step median [5th–95th], success;
    the caption gives CJCC's and CC's medians at the same budget, the issue's yardsticks."""
    runs: dict[tuple, dict[str, list[tuple[Path, dict]]]] = {}  # variant -> task -> (run, results)
    for study, setting in TEAM_SOURCES:
        for d in kept_runs(RESULTS / study, setting):
            r = result(d)
            if r["strategy"] != "djcc" or r["config"]["budget"]["name"] != "laptop":
                continue
            runs.setdefault(team_variant(r["config"]), {}).setdefault(r["scenario"], []).append((d, r))
    lines = [f"DJCC, laptop budget, by buoy learner, {TEAM_SEEDS} seeds ((k): k): tx / collisions per comm slot "
             "(mean), N_step median [5th–95th], success (pooled), train min. `+study=djcc_team`; "
             "independent: `reproduce`, `djcc_exploration` (2 000 test episodes). CJCC / CC: "
             + ", ".join(f"{task} {laptop_median(f'cjcc_{task}')} / {laptop_median(f'cc_{task}')}" for task in TASKS)
             + ".",
             "",
             "| learner | exploration | debris: tx / coll | debris: N_step, success | muling: tx / coll "
             "| muling: N_step, success | min |",
             "|---|---|---|---|---|---|---|"]
    rank = {name: i for i, name in enumerate(TEAM_ORDER)}
    for variant in sorted(runs, key=lambda v: (rank.get(v[0], len(rank)), v[1] != "ε uniform", v)):
        cells, minutes = [], []
        for task in TASKS:
            kept = runs[variant].get(task, [])
            if not kept:
                cells += ["–", "–"]
                continue
            dirs, ev = [d for d, _ in kept], [r for _, r in kept]
            tx = np.mean([r["evaluation"]["transmissions_per_comm_slot"] for r in ev])
            coll = np.mean([r["evaluation"]["collisions_per_comm_slot"] for r in ev])
            minutes += [r["train_wall_s"] / 60 for r in ev]
            cell = learned_dirs(dirs, seeds="")
            cells += [f"{tx:.2f} / {coll:.3f}", cell + (f" ({len(dirs)})" if len(dirs) != TEAM_SEEDS else "")]
        lines.append("| " + " | ".join(variant) + " | " + " | ".join(cells) + f" | {np.mean(minutes):.0f} |")
    return "\n".join(lines) + "\n"


def spliced(readme: str, body: str, start: str = START, end: str = END) -> str:
    if start not in readme or end not in readme:
        raise ValueError(f"README.md has no {start} … {end} block to fill")
    head, rest = readme.split(start, 1)
    _, tail = rest.split(end, 1)
    return f"{head}{start}\n{body}{end}{tail}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="exit 1 if the committed files are stale; write nothing")
    a = ap.parse_args(argv)
    page = ROOT / "docs" / "results" / "headline.md"
    readme = ROOT / "README.md"
    team, targets = team_table(), targets_table()
    text = spliced(readme.read_text(), table(leave_out=README_LEAVES_OUT))
    text = spliced(text, targets, TARGETS_START, TARGETS_END)
    want = {page: "# Headline results\n\n" + table() + "\n## Table II's targets\n\n"
            + targets.replace("](docs/", "](../") + "\n## The buoys' learners on DJCC\n\n" + team,
            readme: text}
    stale = [p for p, text in want.items() if not p.is_file() or p.read_text() != text]
    if a.check:
        for p in stale:
            print(f"{p.relative_to(ROOT)} is stale: run python experiments/headline.py")
        return 1 if stale else 0
    page.parent.mkdir(parents=True, exist_ok=True)
    for p, text in want.items():
        p.write_text(text)
    print(f"wrote {page.relative_to(ROOT)} and the README block")
    return 0


if __name__ == "__main__":
    sys.exit(main())
