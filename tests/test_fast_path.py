"""The fast training path (conf/budget/paper_fast.yaml): `precision=auto` picks bf16 only where the
device computes it natively and a run records its choice resolved; `compile=true` compiles the
Q-networks in place and learns what the eager networks learn; the training bench's roofline counts
the networks' FLOPs and its --compare mode pairs two budgets."""

import json
import platform

import pytest
import torch
from _pipeline import compose_cfg, smoke_cfg
from tensordict import TensorDict

from cppomdp_rl import machine
from cppomdp_rl.envs import EnvConfig
from cppomdp_rl.learners.dqn import DQNConfig, DQNLearner


@pytest.mark.parametrize("flags, expected", [({"avx2", "fma"}, "fp32"), ({"avx2", "avx512_bf16"}, "bf16"),
                                             ({"amx_bf16", "amx_tile"}, "bf16")])
def test_auto_precision_follows_the_cpus_native_bf16(monkeypatch, flags, expected):
    monkeypatch.setattr(machine, "cpu_flags", lambda: flags)
    assert machine.resolve_precision("auto", "cpu") == expected
    assert machine.resolve_precision("fp32", "cpu") == "fp32" and machine.resolve_precision("bf16", "cpu") == "bf16"


@pytest.mark.e2e
def test_a_run_writes_auto_precision_resolved_and_records_the_machine(tmp_path, monkeypatch):
    from cppomdp_rl.training.run import run_experiment

    monkeypatch.setattr(machine, "cpu_flags", lambda: {"avx2"})  # no native bf16: auto is fp32
    cfg = smoke_cfg("oc_debris", "precision=auto", "figures=false", "budget.n_test=8", "budget.planner_n_test=8")
    result = run_experiment(cfg, tmp_path / "run")
    assert result["config"]["precision"] == "fp32" and result["machine"]["native_bf16"] is False
    assert result["machine"]["precision"] == "fp32" and result["machine"]["compile"] is False
    assert result["machine"]["malloc_keeps_freed"] is (platform.libc_ver()[0] == "glibc")
    assert "precision: fp32" in (tmp_path / "run" / "config.yaml").read_text()  # a resume keeps fp32


def test_the_fast_budget_is_table_iis_budget_with_the_fast_learner():
    paper, fast = compose_cfg("+experiment=cjcc_muling", "budget=paper"), compose_cfg("+experiment=cjcc_muling",
                                                                                     "budget=paper_fast")
    for key in ("robot_episodes", "sensor_episodes", "n_rounds", "n_test", "num_envs", "frames_per_env"):
        assert getattr(fast.budget, key) == getattr(paper.budget, key), key
    assert fast.compile and fast.precision == "auto" and not paper.compile and paper.precision == "fp32"
    assert fast.robot == paper.robot and fast.sensors == paper.sensors  # Table II's learner, unchanged
    with pytest.raises(Exception, match="compile"):
        compose_cfg("+experiment=cc_debris", "budget=smoke", "compile=fast")


def batch(B=64, seed=1):
    g = torch.Generator().manual_seed(seed)
    return TensorDict({
        ("robot", "observation"): torch.randint(0, 4, (B, 4, 12, 12), dtype=torch.uint8, generator=g),
        ("robot", "action"): torch.randint(0, 4, (B,), generator=g),
        ("next", "robot", "observation"): torch.randint(0, 4, (B, 4, 12, 12), dtype=torch.uint8, generator=g),
        ("next", "robot", "reward"): torch.randn(B, 1, generator=g),
        ("next", "robot", "done"): torch.zeros(B, 1, dtype=torch.bool),
        ("next", "robot", "terminated"): torch.zeros(B, 1, dtype=torch.bool),
    }, batch_size=[B])


def test_compiled_networks_keep_the_state_dict_and_learn_as_the_eager_ones():
    env = EnvConfig(task="muling", channel="centralized").validate()
    cfg = DQNConfig(width=8, batch_size=32, warmup=0, updates_per_batch=3)
    learners = {}
    for compiled in (False, True):
        torch.manual_seed(0)
        learners[compiled] = DQNLearner("robot", cfg, env, compile=compiled)
        learners[compiled].buffer.extend(batch())
    eager, comp = learners[False], learners[True]
    assert list(comp.policy_state_dict()) == list(eager.policy_state_dict())  # a compiled policy loads eagerly
    losses = {}
    for compiled, learner in learners.items():
        torch.manual_seed(5)  # the same replay samples
        losses[compiled] = [learner.update() for _ in range(4)]
    assert losses[True] == pytest.approx(losses[False], rel=1e-4)
    for a, b in zip(comp.loss.value_network_params.values(True, True), eager.loss.value_network_params.values(True, True)):
        assert torch.allclose(a, b, atol=1e-5)
    assert torch._dynamo.utils.counters["stats"]["unique_graphs"] > 0, "nothing was compiled"


def test_flop_count_is_the_layers_arithmetic():
    from cppomdp_rl.bench.training import FlopCount

    lin, conv = torch.nn.Linear(10, 20), torch.nn.Conv2d(4, 8, 3, padding=1)
    with torch.no_grad(), FlopCount() as c:
        lin(torch.randn(5, 10))
    assert c.flops == 2 * 5 * 10 * 20
    with torch.no_grad(), FlopCount() as c:
        conv(torch.randn(2, 4, 6, 6))
    assert c.flops == 2 * 2 * 8 * 6 * 6 * 4 * 3 * 3
    x = torch.randn(5, 10)
    with FlopCount() as c:  # backward: the weight's gradient only (the input needs none)
        lin(x).sum().backward()
    assert c.flops == 2 * (2 * 5 * 10 * 20)


@pytest.mark.slow
def test_compare_pairs_two_budgets_and_reports_the_roofline(tmp_path):
    from cppomdp_rl.bench.training import main

    out = tmp_path / "compare.json"
    main(["--compare", "smoke", "smoke,robot.batch_size=16,robot.updates_per_batch=2", "--batches", "1",
          "--out", str(out)])
    r = json.loads(out.read_text())
    assert r["roofline"]["fp32_gemm_gflops"] > 0 and r["roofline"]["bf16_gemm_gflops"] > 0
    rows = {row["phase_type"]: row for row in r["rows"]}
    assert set(rows) == {"robot phase", "CJCC sensor phase", "DJCC sensor phase"}
    robot = rows["robot phase"]
    assert robot["base"]["batch_size"] == 32 and robot["new"]["batch_size"] == 16
    assert robot["new"]["updates_per_batch"] == 2
    # the same network FLOPs per sample: twice the updates of half the batch is the same work
    assert robot["new"]["network_gflop_per_batch"] == pytest.approx(robot["base"]["network_gflop_per_batch"])
    for row in rows.values():
        for arm in ("base", "new"):
            a = row[arm]
            assert a["achieved_gflops"] == pytest.approx(a["network_gflop_per_batch"] / a["loop_s_per_batch"])
            assert a["fraction_of_peak"] == pytest.approx(a["achieved_gflops"] / r["roofline"]["fp32_gemm_gflops"])
        assert row["ratio_env_slots_per_s"] == pytest.approx(row["new"]["env_slots_per_s"] / row["base"]["env_slots_per_s"])
