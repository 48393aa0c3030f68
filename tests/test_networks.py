"""Q-network shapes, and which input cells can influence the output (the receptive field)."""

import pytest
import torch

from torchrl.modules import MultiAgentConvNet

from cppomdp_rl.learners.networks import EgoCentre, SensorQNet, robot_qnet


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


@pytest.mark.parametrize("width", [16, 64])
def test_width_sets_the_conv_channels_and_keeps_every_cell(width):
    net = robot_qnet("tiled", 4, 100, width=width)
    assert net[1][0].out_channels == width
    assert net(torch.zeros(2, 4, 12, 12, dtype=torch.uint8)).shape == (2, 4)


def robot_obs(robot, vessel, targets=(), N=12):
    x = torch.zeros(1, 4, N, N)
    x[0, 0] = 1.0  # belief: free
    for tx, ty in targets:
        x[0, 0, ty, tx] = 3.0
    x[0, 2, robot[1], robot[0]] = 1
    x[0, 3, vessel[1], vessel[0]] = 1
    return x


def test_ego_centre_puts_the_robot_in_the_middle_and_keeps_offsets():
    N = 12
    for robot in [(0, 0), (11, 0), (5, 7), (11, 11)]:
        out = EgoCentre(N)(robot_obs(robot, vessel=(4, 11), targets=[(9, 3)]))[0]
        c = N - 1
        assert out.shape == (4, 2 * N - 1, 2 * N - 1)
        # the on-map mask is exactly the N×N map, shifted so the robot sits at the centre
        mask = out[2]
        assert int(mask.sum()) == N * N and mask[c, c] == 1
        assert mask[c - robot[1], c - robot[0]] == 1 and mask[c - robot[1] + N - 1, c - robot[0] + N - 1] == 1
        vy, vx = (out[3] == 1).nonzero()[0].tolist()
        assert (vx - c, vy - c) == (4 - robot[0], 11 - robot[1])  # the vessel's offset from the robot
        ty, tx = (out[0] == 3).nonzero()[0].tolist()
        assert (tx - c, ty - c) == (9 - robot[0], 3 - robot[1])
        assert float(out[0][mask == 0].abs().sum()) == 0.0  # off the map: nothing


def test_ego_is_for_the_robot_only():
    with pytest.raises(ValueError, match=r"sensors\.network='ego'"):
        SensorQNet("ego", 9, 2, 100)


@pytest.mark.parametrize("arch", ["tiled", "table1", "text", "mlp"])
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


@pytest.mark.parametrize("arch", ["tiled", "table1", "text"])
def test_grouped_buoy_convolutions_equal_torchrl_vmap(arch):
    """GroupedMultiAgentConvNet runs the G buoy ConvNets as one grouped convolution: same
    outputs and same parameter gradients as TorchRL's vmapped MultiAgentConvNet it subclasses."""
    torch.manual_seed(0)
    net = SensorQNet(arch, 9, 2, aoi_max=100, width=8)
    x = net.scale(torch.randint(0, 4, (3, 5, 9, 5, 12, 12), dtype=torch.uint8))
    grouped, vmapped = net.conv(x), MultiAgentConvNet.forward(net.conv, x)
    assert grouped.shape == vmapped.shape == (3, 5, 9, vmapped.shape[-1])
    assert torch.allclose(grouped, vmapped, atol=1e-5)
    for key in (("0", "weight"), ("2", "bias")):
        g1 = torch.autograd.grad(grouped.square().sum(), net.conv.params[key], retain_graph=True)[0]
        g2 = torch.autograd.grad(vmapped.square().sum(), net.conv.params[key], retain_graph=True)[0]
        assert torch.allclose(g1, g2, atol=1e-4 * g2.abs().max()), key


@pytest.mark.parametrize("arch", ["tiled", "table1", "text"])
def test_dense_per_buoy_convolutions_on_the_cpu_equal_the_grouped_one(arch, monkeypatch):
    """On the CPU the buoys' ConvNets run as G dense convolutions: the grouped path's outputs to the
    last bit (the same oneDNN kernel per group), and its gradients."""
    torch.manual_seed(0)
    net = SensorQNet(arch, 9, 2, aoi_max=100, width=8)
    x = net.scale(torch.randint(0, 4, (7, 9, 5, 12, 12), dtype=torch.uint8))
    dense = net.conv(x)
    monkeypatch.setattr(type(net.conv), "dense_on_cpu", False)
    grouped = net.conv(x)
    assert torch.allclose(dense, grouped, atol=1e-6)
    for key in (("0", "weight"), ("4", "bias")):
        g1 = torch.autograd.grad(dense.square().sum(), net.conv.params[key], retain_graph=True)[0]
        g2 = torch.autograd.grad(grouped.square().sum(), net.conv.params[key], retain_graph=True)[0]
        assert torch.allclose(g1, g2, atol=1e-5 * g2.abs().max()), key
