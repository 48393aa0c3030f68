"""The link study's summary (cppomdp_rl/studies/link_study.py): every kept run lands in its task, delay and
link column, links ordered by mean loss with the bursty one after the erasure link of equal loss,
and the sender table reads the runs' own counters."""

import json

import numpy as np
import pytest

from cppomdp_rl.studies.link_study import read_runs, settings, summarize

LINKS = {
    "ideal": {"model": "ideal"},
    "erasure": {"model": "erasure", "p": 0.2},
    "heavy": {"model": "erasure", "p": 0.5},
    "ge": {"model": "gilbert_elliott", "p_gb": 0.1, "p_bg": 0.4, "loss_good": 0.0, "loss_bad": 1.0},
}


def write_run(root, experiment, link, delay, median, seed=0, n_step=None, **ev):
    d = root / f"{experiment}_{link}_d{delay}_s{seed}"
    d.mkdir()
    if n_step is not None:
        np.save(d / "n_step_test.npy", np.asarray(n_step, dtype=np.int16))
    blocks = [0.0] * 9
    blocks[1 + median % 8] = 3.0
    blocks[0] += 1.0
    evaluation = {"n_step_p50": median, "n_step_p5": median - 10, "n_step_p25": median - 5,
                  "n_step_p75": median + 5, "n_step_p95": median + 20, "success_rate": 0.9,
                  "heatmap_blocks": blocks, **ev}
    (d / "results.json").write_text(json.dumps({
        "experiment": experiment, "strategy": experiment.split("_")[0], "scenario": experiment.split("_")[1],
        "seed": seed, "evaluation": evaluation,
        "config": {"env": {"link": {**LINKS[link], "delay": delay}}}}))


def test_summary_places_each_run_and_reads_the_sender_counters(tmp_path):
    medians = {}
    for i, (experiment, link, delay) in enumerate(
            (e, lk, d) for e in ("cjcc_debris", "cc_debris", "rc_muling") for lk in LINKS for d in (0, 2)):
        medians[(experiment, link, delay)] = 20 + i
        extra = {"block_repeat_rate": 0.01 * i, "link_loss_rate": 0.001 * i} if experiment.startswith("cjcc") else {}
        write_run(tmp_path, experiment, link, delay, 20 + i, **extra)
    summarize(tmp_path)
    md = (tmp_path / "summary.md").read_text()
    assert (tmp_path / "link.png").stat().st_size > 10_000
    header = next(line for line in md.splitlines() if line.startswith("| strategy |"))
    assert header.split(" | ")[1:] == ["ideal", "erasure p=0.2", "GE bursty (mean loss 0.2, bursts 2.5 slots)",
                                       "erasure p=0.5 |"]
    section = md.split("## debris, delay 2")[1].split("##")[0]
    cc = next(line for line in section.splitlines() if line.startswith("| CC |"))
    want = [medians[("cc_debris", lk, 2)] for lk in ("ideal", "erasure", "ge", "heavy")]
    assert [int(cell.split()[0]) for cell in cc.split(" | ")[1:]] == want
    assert "| RC |" not in section  # no RC debris run: no row
    assert "| CJCC |" in section and "## muling, delay 0" in md
    sender = md.split("## What the learned CJCC sender does")[1]
    i = list(medians).index(("cjcc_debris", "ge", 2))
    ge_row = next(line for line in sender.splitlines() if "| 2 | GE bursty" in line)
    assert ge_row.split(" | ")[4:7] == [f"{0.001 * i:.3f}", f"{0.01 * i:.1%}", f"{1 + (20 + i) % 8}: 75%"]


def test_seeds_of_one_setting_are_pooled_over_their_test_episodes(tmp_path):
    rng = np.random.default_rng(0)
    episodes = {seed: rng.integers(20, 101, 500) for seed in (0, 1)}
    for seed, n in episodes.items():
        write_run(tmp_path, "cjcc_debris", "erasure", 0, int(np.median(n)), seed=seed, n_step=n,
                  block_repeat_rate=0.2 + 0.4 * seed)
    write_run(tmp_path, "cc_debris", "erasure", 0, 50, seed=0)  # one seed: its own figures
    at = settings(read_runs(tmp_path))
    both = np.concatenate(list(episodes.values()))
    cjcc = at[("debris", "cjcc", 0, "erasure p=0.2")]
    assert cjcc["seeds"] == 2 and cjcc["n_step_p50"] == np.percentile(both, 50)
    assert cjcc["n_step_p50"] != np.median(episodes[0]) and cjcc["block_repeat_rate"] == pytest.approx(0.4)
    assert at[("debris", "cc", 0, "erasure p=0.2")]["n_step_p50"] == 50
    summarize(tmp_path)
    md = (tmp_path / "summary.md").read_text()
    row = next(line for line in md.splitlines() if line.startswith("| CJCC |"))
    cell = row.split(" | ")[1].removesuffix(" |")
    assert cell.endswith("(2 seeds)") and cell.startswith(f"{np.percentile(both, 50):.0f} [")
    assert sum(line.startswith("| debris | 0 | erasure p=0.2 |") for line in md.splitlines()) == 2  # a row per seed

    (tmp_path / "cjcc_debris_erasure_d0_s1" / "n_step_test.npy").unlink()
    with pytest.raises(ValueError, match="n_step_test.npy"):
        summarize(tmp_path)
