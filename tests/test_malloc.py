"""machine.keep_freed_memory: glibc keeps freed memory in the process, so that the robot's gradient
steps stop faulting their activations' pages in anew (docs/performance.md, "Page faults"); without
it every step faults megabytes in. Each side runs in a fresh process: the setting cannot be undone."""

import json
import platform
import subprocess
import sys
from pathlib import Path

import pytest

GLIBC = platform.libc_ver()[0] == "glibc"
STEPS = """
import resource, sys, torch
sys.path.insert(0, sys.argv[2])
torch.set_num_threads(1)
from cppomdp_rl.machine import keep_freed_memory
if sys.argv[1] == "keep":
    assert keep_freed_memory()
from test_learner_options import ENV, transitions
from cppomdp_rl.learners.dqn import DQNConfig, DQNLearner
learner = DQNLearner("robot", DQNConfig(width=32, batch_size=128, warmup=0, updates_per_batch=5), ENV)
for seed in range(4):
    learner.buffer.extend(transitions(B=128, seed=seed))
learner.update()  # the first steps allocate what the process then reuses
learner.update()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
learner.update()
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


def page_faults(mode: str) -> int:
    """Minor page faults of 5 gradient steps (batch 128, width 32) after 10 warm-up steps."""
    out = subprocess.run([sys.executable, "-c", STEPS, mode, str(Path(__file__).parent)], capture_output=True,
                         text=True, check=True)
    return int(out.stdout.split()[-1])


@pytest.mark.skipif(not GLIBC, reason="mallopt is glibc's")
def test_kept_memory_is_reused_without_faulting_its_pages_in_again():
    default, keep = page_faults("default"), page_faults("keep")
    map_mb = 128 * 32 * 12 * 12 * 4 / 2**20  # one activation of the first convolution: 2.25 MB
    assert default * 4096 > 5 * map_mb * 2**20, default  # several of them faulted in every step
    assert keep * 10 < default, (keep, default)  # 3-8 against ~15 000 measured; at worst one new 2 MB block


@pytest.mark.e2e
def test_a_run_computes_the_same_numbers_with_and_without_it(tmp_path):
    from _pipeline import cli

    runs = {}
    for keep in ("false", "true"):  # each in its own process: the setting is the process's
        run_dir = tmp_path / keep
        p = cli("+experiment=cjcc_muling", "budget=smoke", "progress=false", "figures=false",
                f"keep_freed_memory={keep}", f"hydra.run.dir={run_dir}", cwd=tmp_path)
        assert p.returncode == 0, p.stderr[-3000:]
        runs[keep] = json.loads((run_dir / "results.json").read_text())
        assert runs[keep]["machine"]["malloc_keeps_freed"] is (keep == "true" and GLIBC)
    assert runs["false"]["evaluation"] == runs["true"]["evaluation"]
    assert (tmp_path / "false" / "n_step_test.npy").read_bytes() == (tmp_path / "true" / "n_step_test.npy").read_bytes()
