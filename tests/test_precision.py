"""precision=bf16: the Q-networks run under bfloat16 autocast, keep fp32 parameters and the fp32
state dict, and return fp32 Q-values close to (but not equal to) the fp32 network's."""

import pytest
import torch
from _pipeline import compose_cfg

from cppomdp_rl.envs import EnvConfig
from cppomdp_rl.learners.dqn import DQNConfig, DQNLearner
from cppomdp_rl.learners.networks import SensorQNet, robot_qnet

NETS = {
    "robot": (lambda: robot_qnet("tiled", 4, 100, width=16), (64, 4, 12, 12)),
    "buoys": (lambda: SensorQNet("tiled", 9, 2, 100, width=16), (64, 9, 5, 12, 12)),
}


@pytest.mark.parametrize("name", NETS)
def test_bf16_keeps_the_state_dict_and_gives_close_fp32_values(name):
    make, shape = NETS[name]
    torch.manual_seed(0)
    fp32 = make()
    bf16 = make().set_precision("bf16")
    assert list(bf16.state_dict()) == list(fp32.state_dict())  # a bf16 policy loads into fp32 and back
    bf16.load_state_dict(fp32.state_dict())
    assert all(p.dtype == torch.float32 for p in bf16.parameters())
    x = torch.randint(0, 4, shape, dtype=torch.uint8)
    with torch.no_grad():
        q32, q16 = fp32(x), bf16(x)
    assert q16.dtype == torch.float32 and q16.shape == q32.shape
    scale = q32.abs().max()
    assert float((q16 - q32).abs().max()) < 0.05 * float(scale)
    assert not torch.equal(q16, q32), "bf16 gave fp32's exact values: autocast did not run"


def test_bf16_learner_takes_a_gradient_step_with_fp32_gradients():
    env = EnvConfig(task="muling", channel="centralized").validate()
    from tensordict import TensorDict

    B, g = 16, "robot"
    data = TensorDict({
        (g, "observation"): torch.randint(0, 4, (B, 4, 12, 12), dtype=torch.uint8),
        (g, "action"): torch.randint(0, 4, (B,)),
        ("next", g, "observation"): torch.randint(0, 4, (B, 4, 12, 12), dtype=torch.uint8),
        ("next", g, "reward"): torch.randn(B, 1),
        ("next", g, "done"): torch.zeros(B, 1, dtype=torch.bool),
        ("next", g, "terminated"): torch.zeros(B, 1, dtype=torch.bool),
    }, batch_size=[B])
    learners, losses = {}, {}
    for precision in ("bf16", "fp32"):  # the same parameters, the same samples
        torch.manual_seed(0)
        learners[precision] = learner = DQNLearner(
            "robot", DQNConfig(width=8, batch_size=8, warmup=8, updates_per_batch=1), env, precision=precision)
        learner.buffer.extend(data)
        torch.manual_seed(3)
        losses[precision] = learner.update()
    params = {k: list(l.loss.value_network_params.values(True, True)) for k, l in learners.items()}
    torch.manual_seed(0)
    before = list(DQNLearner("robot", DQNConfig(width=8), env).loss.value_network_params.values(True, True))
    assert all(p.dtype == torch.float32 for p in params["bf16"])
    # bf16's loss is fp32's to its ~3 digits, not equal; its step moves the same parameters the same way
    assert losses["bf16"] == pytest.approx(losses["fp32"], rel=0.05) and losses["bf16"] != losses["fp32"]
    step16 = torch.cat([(p - p0).detach().flatten() for p, p0 in zip(params["bf16"], before)])
    step32 = torch.cat([(p - p0).detach().flatten() for p, p0 in zip(params["fp32"], before)])
    # Adam's first step is ~lr × the gradient's sign: near-zero gradients may flip, the rest agree
    assert float(torch.nn.functional.cosine_similarity(step16, step32, dim=0)) > 0.8
    assert any(not torch.equal(a, b) for a, b in zip(params["bf16"], before))


def test_unknown_precision_is_rejected_naming_the_key():
    with pytest.raises(ValueError, match="precision='fp16' is invalid"):
        compose_cfg("+experiment=cc_debris", "budget=smoke", "precision=fp16")
    assert compose_cfg("+experiment=cc_debris", "budget=smoke", "precision=bf16").precision == "bf16"
    with pytest.raises(ValueError, match="precision='fp16' is invalid"):
        DQNLearner("robot", DQNConfig(), EnvConfig().validate(), precision="fp16")
