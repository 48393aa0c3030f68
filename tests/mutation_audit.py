"""A mutation audit of the tests: plant one small, plausible bug at a time, run the tests aimed at
it, and report whether they fail (caught) or pass (survived).

    .venv/bin/python tests/mutation_audit.py            # every mutant (a few minutes on 2 cores)
    .venv/bin/python tests/mutation_audit.py --list     # the mutants, without running anything
    .venv/bin/python tests/mutation_audit.py retreat_sign gilbert_elliott_start

Each mutant is a (file, exact text, replacement) edit in place; the file's original bytes are
written back afterwards, whatever happens (an interrupted audit leaves no mutant: the restore runs
in a `finally`). Written by hand because mutmut and its peers mutate every operator in a module and
need hours for the fused step's bit-identity tests; these are the bugs docs/testing.md names.
The audit exits 1 if any mutant survives.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# name → (file, the text that is there, the bug, the quick-tier tests that must catch it)
MUTANTS = {
    "tensor_step_off_map_free": (
        "cppomdp_rl/envs/cppomdp_env.py",
        "entering = torch.where(inside, entering, torch.zeros_like(entering))  # UNKNOWN off the map",
        "entering = torch.where(inside, entering, torch.ones_like(entering))  # UNKNOWN off the map",
        ["tests/test_env_rewards.py"]),
    "retreat_sign": (
        "cppomdp_rl/envs/cppomdp_env.py",
        "chi_net = chi_net - (moved & back).float()",
        "chi_net = chi_net + (moved & back).float()",
        ["tests/test_env_rewards.py"]),
    "delay_boundary": (
        "cppomdp_rl/envs/cppomdp_env.py",
        "newer = (cells >= 0) & (now_a >= age)",
        "newer = (cells >= 0) & (now_a > age)",
        ["tests/test_link.py"]),
    "gilbert_elliott_start": (
        "cppomdp_rl/envs/channels/link.py",
        "self.bad[rows] = u < self.cfg.stationary_bad",
        "self.bad[rows] = u < 1 - self.cfg.stationary_bad",
        ["tests/test_link.py"]),
    "link_loss_rate_kept": (
        "cppomdp_rl/training/evaluation.py",
        'out["link_loss_rate"] = out["link_lost"] / max(out["link_deliveries"], 1)',
        'out["link_loss_rate"] = 1 - out["link_lost"] / max(out["link_deliveries"], 1)',
        ["tests/test_link.py"]),
    "iqm_trim_10": (
        "cppomdp_rl/studies/seed_stats.py",
        "return stats.trim_mean(x, 0.25, axis=axis)",
        "return stats.trim_mean(x, 0.1, axis=axis)",
        ["tests/test_seed_stats.py"]),
    "bootstrap_pooled": (
        "cppomdp_rl/studies/seed_stats.py",
        "res = stats.bootstrap(samples, statistic,",
        "res = stats.bootstrap([np.concatenate(samples)], statistic,",
        ["tests/test_seed_stats.py"]),
    "collision_rule": (
        "cppomdp_rl/envs/channels/distributed.py",
        "single = n_tx == 1",
        "single = n_tx >= 1",
        ["tests/test_channels.py"]),
}


def run(name: str, timeout: float) -> tuple[bool, float, str]:
    """(caught, seconds, the first failing test): the mutant planted, its tests run, the file restored."""
    file, old, new, tests = MUTANTS[name]
    path = ROOT / file
    original = path.read_bytes()
    text = original.decode()
    if text.count(old) != 1:
        raise SystemExit(f"mutant {name}: {file} must hold its text exactly once: {old!r}")
    t0 = time.perf_counter()
    try:
        path.write_text(text.replace(old, new))
        proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *tests],
                              cwd=ROOT, capture_output=True, text=True, timeout=timeout)
    finally:
        path.write_bytes(original)
    failed = next((line.split(" ", 1)[1].split(" - ")[0] for line in proc.stdout.splitlines()
                   if line.startswith("FAILED ")), "")
    return proc.returncode != 0, time.perf_counter() - t0, failed


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("names", nargs="*", help=f"mutants to run (default: all): {', '.join(MUTANTS)}")
    ap.add_argument("--list", action="store_true", help="print the mutants and their tests, run nothing")
    ap.add_argument("--timeout", type=float, default=1200, help="seconds per mutant's tests")
    a = ap.parse_args(argv)
    unknown = [n for n in a.names if n not in MUTANTS]
    if unknown:
        ap.error(f"unknown mutant(s) {unknown}: choose from {', '.join(MUTANTS)}")
    names = a.names or list(MUTANTS)
    if a.list:
        for n in names:
            print(f"{n:26s} {MUTANTS[n][0]}  ->  {' '.join(MUTANTS[n][3])}")
        return 0
    survived = []
    for n in names:
        caught, seconds, failed = run(n, a.timeout)
        print(f"{n:26s} {'caught' if caught else 'SURVIVED':8s} {seconds:6.0f} s  {failed or ' '.join(MUTANTS[n][3])}",
              flush=True)
        survived += [] if caught else [n]
    print(f"{len(names) - len(survived)} of {len(names)} mutants caught" + (f"; survived: {survived}" if survived else ""))
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
