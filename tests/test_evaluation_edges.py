"""Evaluation and reporting at their edges: Ctrl-C during an evaluation exits 130 with a message,
not a traceback; `n_test` episodes are exactly what is played; a broken results.json is named.

Before: SIGINT during evaluation gave a raw traceback (training run and evaluate CLI), evaluate
n_test=10 on 8 grids played 16 episodes, and one truncated results.json aborted `report` with a
JSONDecodeError that did not say which file.
"""

from __future__ import annotations

import pytest
from _pipeline import interrupt_when
from omegaconf import OmegaConf

from cppomdp_rl.cli import report
from cppomdp_rl.envs import EnvConfig
from cppomdp_rl.senders import make_sender
from cppomdp_rl.training.evaluation import evaluate


@pytest.mark.e2e
def test_sigint_during_a_runs_evaluation_exits_130_without_a_traceback(tmp_path):
    run_dir = tmp_path / "run"
    policy = run_dir / "checkpoints" / "policy.pt"  # written just before the evaluation starts
    rc, out, err = interrupt_when(policy, "+experiment=oc_debris", "budget=smoke", "progress=false", "threads=1",
                                  "budget.robot_episodes=8", "budget.n_test=1000000", "budget.eval_envs=64",
                                  f"hydra.run.dir={run_dir}", cwd=tmp_path, delay=1.0)
    assert rc == 130, err[-3000:]
    assert "interrupted: stopped by a signal outside training; results.json is not written" in err, err[-3000:]
    assert f"resume with: python -m cppomdp_rl resume={run_dir}" in err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err[-3000:]
    assert not (run_dir / "results.json").exists()


@pytest.mark.e2e
def test_sigint_during_the_evaluate_cli_exits_130_without_a_traceback(tmp_path, monkeypatch, capsys):
    from cppomdp_rl.cli import evaluate as evaluate_cli

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt  # what Ctrl-C raises mid-evaluation

    monkeypatch.setattr(evaluate_cli, "evaluate", interrupted)
    cfg = OmegaConf.structured(evaluate_cli.EvaluateConfig(robot="random", n_test=4, out=str(tmp_path / "eval.json")))
    with pytest.raises((SystemExit, KeyboardInterrupt)) as e:
        evaluate_cli.main(cfg)  # hydra.main passes a given config straight to the function
    assert e.type is SystemExit and e.value.code == 130
    assert "interrupted: evaluation stopped by a signal; nothing written" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("n_test,num_envs", [(10, 8), (17, 8), (3, 500), (16, 8)])
def test_evaluate_plays_exactly_n_test_episodes(n_test, num_envs):
    cfg = EnvConfig(task="muling", channel="centralized")
    res = evaluate(cfg, "oracle", make_sender("closest", cfg), n_test, num_envs, seed=1)
    assert res["episodes"] == len(res["n_step_all"]) == n_test


@pytest.mark.parametrize("content", ['{"experiment": "oc_muling", "seed": 0, "eval', "", "[1, 2]", '{"seed": 0}'],
                         ids=["truncated", "empty", "not_an_object", "missing_keys"])
def test_report_names_a_broken_results_json(content, tmp_path, capsys):
    path = tmp_path / "sweep" / "3" / "results.json"
    path.parent.mkdir(parents=True)
    path.write_text(content)
    assert report.main([str(tmp_path / "sweep")]) == 2
    err = capsys.readouterr().err
    assert f"error: {path} is not a finished run's results.json" in err, err
    assert not (tmp_path / "sweep" / "report.csv").exists()


def test_block_repeat_rate_counts_a_block_sent_again_at_the_next_communication_slot():
    """RC draws each block uniformly: 1/9 of its blocks after an episode's first repeat the previous
    one (within 3 standard errors); round robin never repeats; a sender stuck on one block always
    does; the distributed and oracle channels have no such figure."""
    import math

    import torch

    from cppomdp_rl.senders.base import BlockChooser

    class Stuck(BlockChooser):
        def choose(self, robot_obs, slot):
            return torch.full((robot_obs.shape[0],), 4, dtype=torch.long, device=robot_obs.device)

    cfg = EnvConfig(task="debris", channel="centralized")
    rc = evaluate(cfg, "oracle", make_sender("random", cfg, seed=1), 600, 300, seed=3)
    n = (rc["n_step_mean"] / cfg.K_p) * rc["episodes"]  # about the blocks sent (an upper bound)
    assert abs(rc["block_repeat_rate"] - 1 / 9) < 3 * math.sqrt((1 / 9) * (8 / 9) / (0.6 * n))
    assert evaluate(cfg, "oracle", make_sender("round_robin", cfg), 50, 50, seed=3)["block_repeat_rate"] == 0.0
    assert evaluate(cfg, "oracle", Stuck(cfg), 50, 50, seed=3)["block_repeat_rate"] == 1.0
    for channel, sender in (("distributed", "aloha"), ("oracle", "silent")):
        other = EnvConfig(task="debris", channel=channel)
        assert "block_repeat_rate" not in evaluate(other, "oracle", make_sender(sender, other), 8, 8, seed=3)


def test_robot_block_share_reads_whether_the_delivered_block_follows_the_robot():
    """CC sends the robot's own block: share 1, every delivery on the diagonal. A sender stuck on
    block 4 has all its deliveries in column 4, diagonal only where the robot stood in block 4. RC
    lands near 1/9. The delivered block's information on the robot's block is 1 for CC, 0 for the
    stuck sender and about 0 for RC. The matrix's column sums are the delivered-block heatmap;
    silent buoys deliver nothing, and both figures are then None."""
    import math

    import numpy as np
    import torch

    from cppomdp_rl.senders.base import BlockChooser

    class Stuck(BlockChooser):
        def choose(self, robot_obs, slot):
            return torch.full((robot_obs.shape[0],), 4, dtype=torch.long, device=robot_obs.device)

    cfg = EnvConfig(task="debris", channel="centralized")
    cc = evaluate(cfg, "oracle", make_sender("closest", cfg), 60, 60, seed=3)
    m = np.asarray(cc["heatmap_blocks_by_robot_block"])
    assert cc["robot_block_share"] == 1.0 and np.allclose(m, np.diag(np.diag(m))) and m.sum() == pytest.approx(1)
    assert cc["robot_block_information"] == pytest.approx(1.0)
    stuck = evaluate(cfg, "oracle", Stuck(cfg), 60, 60, seed=3)
    m = np.asarray(stuck["heatmap_blocks_by_robot_block"])
    assert m[:, 4].sum() == pytest.approx(1) and stuck["robot_block_share"] == pytest.approx(m[4, 4])
    assert 0 < stuck["robot_block_share"] < 0.5 and stuck["robot_block_information"] == pytest.approx(0.0, abs=1e-9)
    rc = evaluate(cfg, "oracle", make_sender("random", cfg, seed=1), 300, 300, seed=3)
    m = np.asarray(rc["heatmap_blocks_by_robot_block"])
    assert np.allclose(m.sum(0), rc["heatmap_blocks"])
    n = (rc["n_step_mean"] / cfg.K_p) * rc["episodes"]  # about the blocks sent (an upper bound)
    assert abs(rc["robot_block_share"] - 1 / 9) < 3 * math.sqrt((1 / 9) * (8 / 9) / (0.6 * n))
    assert 0 <= rc["robot_block_information"] < 0.05  # independent of the robot, up to the estimate's bias
    djcc = EnvConfig(task="debris", channel="distributed")
    silent = evaluate(djcc, "oracle", make_sender("silent", djcc), 8, 8, seed=3)
    assert silent["robot_block_share"] is None and silent["robot_block_information"] is None


@pytest.mark.parametrize("strategy,channel", [("djcc", "distributed"), ("cjcc", "centralized")])
def test_networks_run_only_on_grids_still_playing_and_the_results_do_not_change(strategy, channel, monkeypatch):
    """Grids that have played their quota are frozen; skipping the robot's and the learned sensors'
    networks there must leave every episode as it was, and must skip rows (random-weight nets)."""
    import torch

    from cppomdp_rl.learners.dqn import DQNConfig, greedy_policy
    from cppomdp_rl.senders.base import CommSlotsOnly
    from cppomdp_rl.training import evaluation

    cfg = EnvConfig(task="muling", channel=channel)
    torch.manual_seed(0)
    robot = greedy_policy("robot", DQNConfig(width=8), cfg)
    sensors = greedy_policy("sensors", DQNConfig(width=8), cfg)
    rows_seen = []
    robot[0].register_forward_hook(lambda m, args, out: rows_seen.append(args[0].shape[0]))

    def run():
        rows_seen.clear()
        return evaluation.evaluate(cfg, robot, CommSlotsOnly(sensors), 40, 16, seed=3)

    skipped = run()
    skipped_rows = sum(rows_seen)
    monkeypatch.setattr(evaluation, "OnLiveGrids", lambda module: module)  # every grid, every slot
    everywhere = run()
    assert skipped_rows < sum(rows_seen)  # the quota's tail ran on fewer grids
    for key in ("n_step_all", "success_rate", "transmissions_per_comm_slot", "collisions_per_comm_slot",
                "heatmap_visits", "heatmap_blocks"):
        assert skipped[key] == everywhere[key], key


def test_a_random_robot_plays_every_grid_so_its_episodes_stay_as_they_were(monkeypatch):
    """Its moves are drawn per grid: on fewer grids it would draw other numbers for the live ones."""
    from cppomdp_rl.planners import RandomRobot
    from cppomdp_rl.training import evaluation

    cfg = EnvConfig(task="debris", channel="centralized")
    run = lambda: evaluation.evaluate(cfg, RandomRobot(seed=4), make_sender("closest", cfg), 40, 16, seed=3)  # noqa: E731
    skipped = run()
    monkeypatch.setattr(evaluation, "OnLiveGrids", lambda module: module)
    everywhere = run()
    assert skipped["heatmap_visits"] == everywhere["heatmap_visits"]  # the cells its moves took it to
    assert skipped["n_step_all"] == everywhere["n_step_all"]
