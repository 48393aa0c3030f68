"""Learning from a planner's demonstrations (robot.demo_planner; DQfD): the large-margin loss on
hand-made Q-values, the demonstration buffer holds the planner's own moves and is never overwritten,
minibatches mix both buffers, the margin teaches the demonstrated action, a run resumes exactly,
and bad settings are refused naming the key."""

from __future__ import annotations

import dataclasses

import pytest
import torch
from _pipeline import assert_same_weights, compose_cfg, policy_weights, smoke_cfg, stop_after_first_chunk
from tensordict.nn import TensorDictModuleBase

from cppomdp_rl import planners
from cppomdp_rl.learners import make_learner
from cppomdp_rl.learners.dqn import large_margin_loss
from cppomdp_rl.training import demonstrations
from cppomdp_rl.training.rounds import schedule
from cppomdp_rl.training.run import run_experiment
from cppomdp_rl.config.strategies import strategy_of

ACTION = 2


class FixedPlanner(TensorDictModuleBase):
    """A planner that always moves ACTION: whatever its demonstrations hold came from it."""
    in_keys, out_keys = [("robot", "observation")], [("robot", "action")]

    def __init__(self, env):
        super().__init__()

    def forward(self, td):
        td.set(("robot", "action"), torch.full(td.batch_size, ACTION, dtype=torch.long))
        return td


def test_the_large_margin_loss_by_hand():
    q = torch.tensor([[1.0, 2.0, 0.5, 0.0], [1.0, 2.0, 0.5, 0.0], [3.0, 0.0, 0.0, 0.0]])
    # row 0, expert 0: max(1, 2.8, 1.3, 0.8) - 1 = 1.8; row 1, expert 1: max(1.8, 2, 1.3, .8) - 2 = 0;
    # row 2, expert 0 leads by 3 > 0.8: 0
    assert large_margin_loss(q, torch.tensor([0, 1, 0]), 0.8).item() == pytest.approx(1.8 / 3)
    assert large_margin_loss(q[:1], torch.tensor([2]), 0.0).item() == pytest.approx(1.5)


@pytest.fixture
def fixed_planner(monkeypatch):
    monkeypatch.setitem(planners.PLANNERS, "fixed", FixedPlanner)


def demo_setup(*overrides):
    torch.manual_seed(3)  # an initial network whose greedy move is not ACTION (asserted where it matters)
    cfg = smoke_cfg("cc_muling", "robot.demo_planner=fixed", "robot.demo_episodes=10", *overrides)
    learner = make_learner("robot", cfg.robot, cfg.env, "cpu", demo_capacity=demonstrations.capacity(cfg))
    phase = schedule(False, 1, cfg.budget.robot_episodes, 0)[0]
    strategy = strategy_of(cfg)
    sender_for = lambda p, seed: strategy.sender_for(p, {}, cfg, seed)  # noqa: E731
    return cfg, learner, phase, sender_for


def test_the_demonstrations_are_the_planners_moves_and_fit_their_buffer(fixed_planner):
    cfg, learner, phase, sender_for = demo_setup()
    record = {}
    episodes = demonstrations.collect(cfg, learner, sender_for, phase, record)
    demos = learner.demos[: len(learner.demos)]
    assert episodes >= 10 and record["demo_episodes"] == episodes
    assert int(demos.get(("next", "robot", "done")).sum()) == episodes  # every ended episode is in the buffer
    assert record["demo_transitions"] == len(learner.demos) <= demonstrations.capacity(cfg)
    assert (demos.get(("robot", "action")) == ACTION).all()
    assert len(learner.buffer) == 0  # the robot's own replay is untouched


def test_a_minibatch_takes_its_share_from_the_demonstrations(fixed_planner, monkeypatch):
    cfg, learner, phase, sender_for = demo_setup("robot.batch_size=32", "robot.demo_share=0.25", "robot.warmup=0")
    demonstrations.collect(cfg, learner, sender_for, phase, {})
    own = learner.demos[:200].clone()
    own.set(("robot", "action"), torch.zeros_like(own.get(("robot", "action"))))  # the robot's moves: 0
    learner.buffer.extend(own)
    seen = []
    loss = learner.loss.forward
    monkeypatch.setattr(learner.loss, "forward", lambda td: seen.append(td.get(("robot", "action"))) or loss(td))
    learner.update()
    for actions in seen:
        assert actions.numel() == 32 and int((actions == ACTION).sum()) == 8


def test_the_margin_teaches_the_demonstrated_action(fixed_planner):
    cfg, learner, phase, sender_for = demo_setup("robot.batch_size=64", "robot.demo_share=0.5", "robot.warmup=0",
                                                 "robot.updates_per_batch=150", "robot.demo_weight=5.0")
    demonstrations.collect(cfg, learner, sender_for, phase, {})
    own = learner.demos[:500].clone()
    own.set(("robot", "action"), torch.randint(0, 4, own.batch_size))  # the robot explores at random
    learner.buffer.extend(own)
    obs = learner.demos[:500].select(("robot", "observation"))

    def agreement():
        with torch.no_grad():
            return float((learner.greedy(obs.clone()).get(("robot", "action")) == ACTION).float().mean())

    before = agreement()
    learner.update()
    assert before < 0.9 and agreement() > 0.95


def test_pretraining_on_the_demonstrations_alone_teaches_their_action(fixed_planner):
    cfg, learner, phase, sender_for = demo_setup("robot.batch_size=64", "robot.demo_pretrain_steps=150",
                                                 "robot.demo_weight=5.0")
    record = {}
    obs = None

    def agreement():
        with torch.no_grad():
            return float((learner.greedy(obs.clone()).get(("robot", "action")) == ACTION).float().mean())

    learner.pretrain(0)  # no steps: nothing changes, no loss
    assert learner.grad_steps == 0
    before = {k: v.clone() for k, v in learner.greedy[0].module.state_dict().items()}
    demonstrations.collect(cfg, learner, sender_for, phase, record)  # collects, then pre-trains
    obs = learner.demos[:500].select(("robot", "observation"))
    assert record["demo_pretrain_steps"] == learner.grad_steps == 150 and record["demo_pretrain_loss"] > 0
    assert len(learner.buffer) == 0 and agreement() > 0.95
    assert any(not torch.equal(before[k], v) for k, v in learner.greedy[0].module.state_dict().items())


@pytest.mark.e2e
def test_a_run_with_demonstrations_resumes_exactly(tmp_path, monkeypatch):
    overrides = ("robot.demo_planner=oracle", "robot.demo_episodes=8", "robot.demo_pretrain_steps=5", "budget.n_test=40",
                 "figures=false")
    ref = run_experiment(smoke_cfg("oc_muling", *overrides), tmp_path / "ref")
    assert ref["phases"][0]["demo_episodes"] >= 8
    cfg = smoke_cfg("oc_muling", *overrides)
    stop_after_first_chunk(cfg, tmp_path / "run", monkeypatch)
    r = run_experiment(dataclasses.replace(cfg, resume=str(tmp_path / "run")), tmp_path / "unused")
    assert r["evaluation"] == ref["evaluation"]
    assert_same_weights(policy_weights(tmp_path / "run"), policy_weights(tmp_path / "ref"))


@pytest.mark.parametrize("override, key", [
    ("sensors.demo_planner=belief", "sensors.demo_planner"),
    ("robot.demo_planner=astar", "robot.demo_planner"),
    ("robot.demo_share=1.0", "robot.demo_share"),
    ("robot.demo_episodes=0", "robot.demo_episodes"),
    ("robot.demo_pretrain_steps=-1", "robot.demo_pretrain_steps"),
])
def test_bad_demonstration_settings_are_named(override, key):
    extra = () if override.startswith("robot.demo_planner") or override.startswith("sensors") else (
        "robot.demo_planner=belief",)
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        compose_cfg("+experiment=cjcc_muling", override, *extra)


def test_demonstrations_and_prioritized_replay_are_refused_together():
    with pytest.raises(ValueError, match=r"robot\.prioritized"):
        compose_cfg("+experiment=cc_muling", "robot.demo_planner=belief", "robot.prioritized=true")
