"""Collect a sweep's runs into one CSV and a plot of N_step against the swept values.

    python -m cppomdp_rl -m +experiment=djcc_muling env.K_p=3,5,10 env.eta=0.5,1,2
    python -m cppomdp_rl.cli.report multirun/djcc_muling/<time>
    python -m cppomdp_rl.cli.report --study kp_eta     # a study's kept runs and docs/results/kp_eta.md
    python -m cppomdp_rl.cli.report --study kp_eta --keep-from experiments/runs   # keep its finished runs first
    python -m cppomdp_rl.cli.report --study paper_budget --pack-from ~/runs  # carry its stopped runs (training/carry.py)
    python -m cppomdp_rl.cli.report --study paper_budget --pack-from ~/runs --exact  # from their last phase boundary

Every `results.json` below the directory is one row; the swept keys are the config keys whose
values differ between rows. Writes <dir>/report.csv and <dir>/report.png, and <dir>/report.md:
one row per setting (the swept values other than the seed), seeds pooled, with the IQM of N_step
and the success rate, each with a 95 % stratified bootstrap interval (cppomdp_rl/studies/seed_stats.py).
"""

from __future__ import annotations

import sys
from pathlib import Path

from ..studies.report import write


def main(argv=None) -> int:
    import argparse

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("root", nargs="?", type=Path, help="a multirun directory (or a study's kept runs)")
    ap.add_argument("--study", help="a study's name: its kept runs (experiments/results/<study>) and its page "
                                    "(docs/results/<study>.md) are rewritten")
    ap.add_argument("--keep-from", type=Path, metavar="RUNS_DIR",
                    help="with --study: first keep the study's finished runs from RUNS_DIR/<study>/ (a study "
                         "still running, or trained in another checkout), with a PROVENANCE.md entry")
    ap.add_argument("--pack-from", type=Path, metavar="RUNS_DIR",
                    help="with --study: pack the study's stopped runs in RUNS_DIR/<study>/ without their replay "
                         "buffers into experiments/stopped/<study>/, where the study continues them (on any machine)")
    ap.add_argument("--exact", action="store_true",
                    help="with --pack-from: pack each run as it stood at its last phase boundary, so that it resumes "
                         "exactly (the partial phase is trained again)")
    a = ap.parse_args(argv)
    if (a.root is None) == (a.study is None):
        ap.error("give a directory or --study NAME")
    for flag, runs in (("--keep-from", a.keep_from), ("--pack-from", a.pack_from)):
        if runs is not None and (a.study is None or not (runs / a.study).is_dir()):
            ap.error(f"{flag} {runs}: needs --study NAME and a folder {runs}/<NAME>/")
    if a.exact and a.pack_from is None:
        ap.error("--exact goes with --pack-from RUNS_DIR")
    try:
        if a.study:
            from ..studies.config import StudyConfig

            where = StudyConfig()  # the default folders a study keeps its runs and its page in
            root, page = Path(where.results_dir) / a.study, Path(where.page) / f"{a.study}.md"
            from ..studies.training_study import collect, pack_stopped, study_summary, write_outputs

            summary = study_summary(a.study)
            if a.keep_from is not None:  # collect writes the report, the page and the summary
                kept = collect(a.study, a.keep_from, Path(where.results_dir), Path(where.page), summary,
                               command=f"python -m cppomdp_rl.cli.report {' '.join(argv if argv is not None else sys.argv[1:])}",
                               stopped_root=Path(where.stopped_dir))
                print(f"kept {len(kept)} new run(s) in {root}: {', '.join(kept) or 'none'}; wrote {page}")
            if a.pack_from is not None:
                for run, at in pack_stopped(a.study, a.pack_from, Path(where.stopped_dir), a.exact):
                    if at is None:
                        print(f"not packed {run}: no checkpoints/phase_start.pt (still in its first phase, or trained by "
                              "a version that did not write it)")
                        continue
                    print(f"packed {run} into {Path(where.stopped_dir) / a.study / run} at {at['phase']}, episode "
                          f"{at['phase_episodes']} ({'exact' if at['exact'] else 'buffers of ' + ', '.join(at['buffers_lost']) + ' dropped'})")
            if a.keep_from is not None or a.pack_from is not None:
                return 0
            write_outputs(a.study, root, Path(where.page), summary)  # (reproduce's summary: the paper's table)
            print(f"wrote {root}/report.csv, {root}/report.png and {page}" + (f", and {summary}'s" if summary else ""))
            return 0
        rows, swept = write(a.root)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    root = a.root
    print(f"{len(rows)} runs, swept: {', '.join(swept) or 'nothing'}\nwrote {root / 'report.csv'}, "
          f"{root / 'report.md'} and {root / 'report.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
