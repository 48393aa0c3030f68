"""Q-network shapes, and which input cells can influence the output (the receptive field)."""

import pytest
import torch

from cppomdp_rl.learners.networks import SensorQNet, robot_qnet


def cells_seen(arch: str, N: int = 12) -> torch.Tensor:
    net = robot_qnet(arch, 4, 100, N=N, block=N // 3)
    x = torch.zeros(1, 4, N, N, requires_grad=True)
    net[1](x).sum().backward()  # the conv stack: ReLU of zero bias may hide a path, so use the grad graph
    return x.grad.abs().sum((0, 1)) > 0


@pytest.mark.parametrize("arch", ["tiled", "text"])
def test_default_and_text_networks_see_every_cell(arch):
    assert bool(cells_seen(arch).all())


def test_table1_literal_is_blind_beyond_row_and_column_6():
    seen = cells_seen("table1")
    assert int(seen.sum()) == 49
    assert bool(seen[:7, :7].all()) and not bool(seen[7:].any()) and not bool(seen[:, 7:].any())


@pytest.mark.parametrize("arch", ["tiled", "table1", "text"])
@pytest.mark.parametrize("share", [False, True])
def test_sensor_network_shapes_and_independence(arch, share):
    net = SensorQNet(arch, 9, 2, 100, share_params=share)
    x = torch.randint(0, 4, (3, 9, 5, 12, 12), dtype=torch.uint8)
    q = net(x)
    assert q.shape == (3, 9, 2)
    # buoy 0's Q-values do not depend on buoy 1's observation
    x2 = x.clone()
    x2[:, 1] = 0
    assert torch.allclose(net(x2)[:, 0], q[:, 0])
    assert robot_qnet(arch, 4, 100)(x[:, 0, :4]).shape == (3, 4)


def test_separate_buoy_networks_have_separate_parameters():
    net = SensorQNet("tiled", 9, 2, 100, share_params=False)
    x = torch.randint(0, 4, (2, 1, 5, 12, 12), dtype=torch.uint8).expand(2, 9, 5, 12, 12)
    q = net(x)
    assert not torch.allclose(q[:, 0], q[:, 1])  # same input, different weights
