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

    learner = DQNLearner("robot", DQNConfig(width=8, batch_size=8, warmup=8, updates_per_batch=1), env,
                         precision="bf16")

    B, g = 16, "robot"
    data = TensorDict({
        (g, "observation"): torch.randint(0, 4, (B, 4, 12, 12), dtype=torch.uint8),
        (g, "action"): torch.randint(0, 4, (B,)),
        ("next", g, "observation"): torch.randint(0, 4, (B, 4, 12, 12), dtype=torch.uint8),
        ("next", g, "reward"): torch.randn(B, 1),
        ("next", g, "done"): torch.zeros(B, 1, dtype=torch.bool),
        ("next", g, "terminated"): torch.zeros(B, 1, dtype=torch.bool),
    }, batch_size=[B])
    learner.buffer.extend(data)
    before = [p.detach().clone() for p in learner.loss.value_network_params.values(True, True)]
    assert learner.update() is not None
    after = list(learner.loss.value_network_params.values(True, True))
    assert all(p.dtype == torch.float32 for p in after)
    assert any(not torch.equal(a, b) for a, b in zip(after, before))


def test_unknown_precision_is_rejected_naming_the_key():
    with pytest.raises(ValueError, match="precision='fp16' is invalid"):
        compose_cfg("+experiment=cc_debris", "budget=smoke", "precision=fp16")
    assert compose_cfg("+experiment=cc_debris", "budget=smoke", "precision=bf16").precision == "bf16"
    with pytest.raises(ValueError, match="precision='fp16' is invalid"):
        DQNLearner("robot", DQNConfig(), EnvConfig().validate(), precision="fp16")
