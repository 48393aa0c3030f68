"""glibc's malloc keeping freed memory (machine.keep_freed_memory, what training does) against its
own default, on Table II's training loop: `bench.training --budget paper` in fresh processes that
alternate the two settings (a process cannot undo it), so that both see the same minutes of the
machine. Per phase type: each process's rates, and the paired ratios keep / default. Writes JSON.

    python -m cppomdp_rl.bench.malloc --rounds 3 --batches 2 --out experiments/bench/malloc.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from ..machine import cpu_name
from .training import write

MODES = ("default", "keep")
KEPT = ("robot_slots_per_s", "grad_samples_per_s", "loop_s_per_batch", "network_only_s_per_batch", "fraction_of_ceiling")


def one_process(mode: str, budget: str, batches: int) -> dict:
    """`bench.training --budget` in a fresh process with `--malloc mode`: phase type → its row."""
    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "training.json"
        subprocess.run([sys.executable, "-m", "cppomdp_rl.bench.training", "--budget", budget, "--batches", str(batches),
                        "--ceiling-every", str(batches), "--malloc", mode, "--out", str(out)], check=True)
        return {r["phase_type"]: {k: r[k] for k in KEPT} for r in json.loads(out.read_text())["rows"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=3, help="pairs of processes, default then keep")
    ap.add_argument("--batches", type=int, default=2, help="timed collector batches per phase type and process")
    ap.add_argument("--budget", default="paper")
    ap.add_argument("--out", default="bench_results/malloc.json")
    a = ap.parse_args(argv)
    if a.rounds < 1 or a.batches < 1:
        raise ValueError(f"--rounds={a.rounds} and --batches={a.batches} must be >= 1")
    runs = [{"round": r, "malloc": mode, "rows": one_process(mode, a.budget, a.batches)}
            for r in range(a.rounds) for mode in MODES]
    summary = {}
    for phase in runs[0]["rows"]:
        rate = {m: [run["rows"][phase]["robot_slots_per_s"] for run in runs if run["malloc"] == m] for m in MODES}
        ratios = [k / d for d, k in zip(rate["default"], rate["keep"])]
        summary[phase] = {"robot_slots_per_s": rate, "paired_ratios": ratios, "median_ratio": statistics.median(ratios)}
        print(f"{phase:18s}: keep / default robot slots/s, paired: "
              + ", ".join(f"{x:.2f}" for x in ratios) + f" (median {statistics.median(ratios):.2f})", flush=True)
    write({"benchmark": "malloc", "budget": a.budget, "batches": a.batches, "machine": cpu_name(),
           "note": "processes alternate default, keep; one torch thread each unless OMP_NUM_THREADS says otherwise",
           "summary": summary, "runs": runs}, a.out)


if __name__ == "__main__":
    main()
