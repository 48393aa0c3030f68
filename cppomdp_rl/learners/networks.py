"""Q-networks of Sec. IV-B and Table I, built from TorchRL's ConvNet / MultiAgentConvNet / MLP.

`table1` is Table I as SPEC reads it: conv 3×3 s1 → 64, conv 3×3 s4 → 64, conv 3×3 s4 → 64
(padding 1: 12×12 → 12×12 → 3×3 → 1×1), ReLU, linear 64 → |A|. Its receptive field is blind:
the last 3×3/s4 conv on a 3×3 map sees only its top-left 2×2, so the output depends on 49 of the
144 cells (rows and columns 0–6; the vessel's row is never seen; tests/test_networks.py).
`tiled` (the default) keeps Table I's depth and widths and changes only kernels: conv 3×3 s1,
conv (N/3)×(N/3) s(N/3) — one output per communication block — then conv 3×3 s1 to 1×1, so every
cell reaches the output. `text` is the text's "four convolutional layers followed by two fully
connected layers": conv 3×3 s1,s1,s2,s2 → 64 (12 → 12 → 12 → 6 → 3), linear 576 → 64, ReLU,
linear 64 → |A|.

Two cheaper families, for CPU budgets (a conv step costs ~7× an MLP step on this CPU: docs/performance.md):
`mlp` flattens the map into an MLP (256, 256); `ego` (robot only) first re-centres the map on the
robot (`EgoCentre`: a (2N−1)×(2N−1) canvas, one channel marking on-map cells in place of the now
constant robot one-hot), then the same MLP. Moving toward a target is then the same input→action
map wherever the robot is, which the absolute-coordinate networks must learn once per position.

Observations arrive as uint8; `ObsScale` turns them into floats in [0, 1] per channel (belief /3,
AoI / its cap, one-hots as they are), so replay storage stays compact.
"""

from __future__ import annotations

import torch
from torch import nn
from torchrl.modules import MLP, ConvNet, MultiAgentConvNet, MultiAgentMLP
from torchrl.modules.models.utils import SquashDims

ARCHITECTURES = ("tiled", "table1", "text", "mlp", "ego")
ROBOT_ONLY = ("ego",)  # needs the robot one-hot; a sensor acts on absolute blocks


class ObsScale(nn.Module):
    """uint8 observations → floats in [0, 1] per channel; `channels_last` lays a 4-d batch out
    NHWC, the layout oneDNN's convolutions run fastest in on a CPU (robot update ~25 % faster)."""

    def __init__(self, scales: list[float], channels_last: bool = False):
        super().__init__()
        self.register_buffer("scale", torch.tensor(scales, dtype=torch.float32)[:, None, None])
        self.channels_last = channels_last

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        x = obs.float() * self.scale
        if self.channels_last and x.dim() == 4:
            x = x.contiguous(memory_format=torch.channels_last)
        return x


class EgoCentre(nn.Module):
    """[*, 4, N, N] robot observation → [*, 4, 2N−1, 2N−1] centred on the robot.

    Channels out: belief, AoI, on-map mask, vessel one-hot. Written by hand because no library
    layer re-centres a batch of maps on a per-sample position; it is one gather, no loop.
    """

    def __init__(self, N: int):
        super().__init__()
        self.N = N
        self.register_buffer("offsets", torch.arange(2 * N - 1) - (N - 1))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        N, lead = self.N, x.shape[:-3]
        x = x.reshape(-1, 4, N * N)
        pos = (x[:, 2] == 1).to(torch.uint8).argmax(-1)  # itself (a teammate, with several robots, is 2)
        ry, rx = pos // N, pos % N
        ys, xs = ry[:, None] + self.offsets, rx[:, None] + self.offsets  # [b, 2N-1]
        valid = ((ys >= 0) & (ys < N))[:, :, None] & ((xs >= 0) & (xs < N))[:, None, :]
        idx = (ys.clamp(0, N - 1) * N)[:, :, None] + xs.clamp(0, N - 1)[:, None, :]  # [b, 2N-1, 2N-1]
        src = torch.stack([x[:, 0], x[:, 1], x[:, 3]], 1)
        out = src.gather(-1, idx.flatten(1)[:, None].expand(-1, 3, -1)).view(-1, 3, 2 * N - 1, 2 * N - 1)
        valid = valid.to(out.dtype)
        out = torch.cat([out[:, :2] * valid[:, None], valid[:, None], out[:, 2:] * valid[:, None]], 1)
        return out.view(*lead, 4, 2 * N - 1, 2 * N - 1)


MLP_CELLS = [256, 256]

PRECISIONS = ("fp32", "bf16")


class Precision(nn.Module):
    """Runs the Q-network's layers under `torch.autocast` in bfloat16 and returns float32 Q-values.

    A mixin for the Q-networks below, so that the precision changes no parameter name: a policy
    trained in bf16 loads into an fp32 network and back. Parameters, gradients and Adam's state stay
    float32 (autocast casts per op), so no loss scaling is needed. Measured on a 2-vCPU Xeon with
    AMX-bf16 (docs/performance.md): robot inference ~1.6x faster, its update ~1.2x, the buoys'
    inference slower, and no gain inside the training loop. The Q-values carry bf16's ~3
    significant digits, which changes the greedy action on near-ties.
    """

    precision = "fp32"

    def set_precision(self, precision: str) -> "Precision":
        if precision not in PRECISIONS:
            raise ValueError(f"precision={precision!r} is invalid: choose one of {PRECISIONS}")
        self.precision = precision
        return self

    def __call__(self, obs: torch.Tensor) -> torch.Tensor:
        if self.precision == "fp32":
            return super().__call__(obs)
        with torch.autocast(device_type=obs.device.type, dtype=torch.bfloat16):
            return super().__call__(obs).float()


class RobotQNet(Precision, nn.Sequential):
    """The robot's Q-network: an nn.Sequential (same state dict) with a settable precision."""


class GroupedMultiAgentConvNet(MultiAgentConvNet):
    """TorchRL's MultiAgentConvNet (same parameters, same state dict, same outputs) whose G
    per-agent ConvNets run without vmap: on a CPU as G dense NHWC convolutions per layer, elsewhere
    as one grouped convolution per layer.

    Written because MultiAgentConvNet vmaps the agents' ConvNet, and on a CPU the vmapped
    convolution is ~3x slower than a grouped one (9 buoys, batch 200, width 32: 90 ms against
    31 ms a forward). oneDNN's grouped NHWC kernel is in turn slower than G dense calls of its
    ordinary one (9 buoys, width 32, one thread: acting on 256 grids 185-190 ms against 306-349 ms,
    forward + backward on 128 samples 284-302 ms against 375-454 ms; the same outputs to the last
    bit), hence the loop over the G weight sets on the CPU. Shared or centralized variants, and
    layers other than zero-padded Conv2d, activations and the final SquashDims, fall back to the
    parent's vmap.
    """

    dense_on_cpu = True  # False: the grouped convolution on every device (tests compare the two)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.groupable = not (self.share_params or self.centralized) and all(
            isinstance(m, (nn.Conv2d, SquashDims, nn.ReLU, nn.Tanh, nn.ELU, nn.LeakyReLU))
            and getattr(m, "padding_mode", "zeros") == "zeros" for m in self._empty_net)

    def forward(self, inputs: torch.Tensor) -> torch.Tensor:
        if inputs.dim() < 5 or not self.groupable:
            return super().forward(inputs)
        G, lead = self.n_agents, inputs.shape[:-4]
        if self.dense_on_cpu and inputs.device.type == "cpu":
            return self._dense(inputs.reshape(-1, *inputs.shape[-4:])).reshape(*lead, G, -1)
        x = inputs.reshape(-1, G * inputs.shape[-3], *inputs.shape[-2:]).contiguous(memory_format=torch.channels_last)
        for i, layer in enumerate(self._empty_net):
            if isinstance(layer, nn.Conv2d):
                w, b = self.params[str(i), "weight"], self.params[str(i), "bias"]
                x = nn.functional.conv2d(x, w.flatten(0, 1), b.flatten(), layer.stride, layer.padding,
                                         layer.dilation, groups=G)
            elif isinstance(layer, SquashDims):  # per agent: [b, G*C, H, W] -> [b, G, C*H*W]
                x = x.reshape(x.shape[0], G, -1)
            else:
                x = layer(x)
        return x.reshape(*lead, G, -1)

    def _dense(self, inputs: torch.Tensor) -> torch.Tensor:
        """[b, G, C, H, W] -> [b, G, features]: each agent's ConvNet as dense NHWC convolutions."""
        outs = []
        for g in range(self.n_agents):  # G weight sets, each a dense convolution (see the class docstring)
            x = inputs[:, g].contiguous(memory_format=torch.channels_last)
            for i, layer in enumerate(self._empty_net):
                if isinstance(layer, nn.Conv2d):
                    x = nn.functional.conv2d(x, self.params[str(i), "weight"][g], self.params[str(i), "bias"][g],
                                             layer.stride, layer.padding, layer.dilation)
                elif isinstance(layer, SquashDims):
                    x = x.reshape(x.shape[0], -1)
                else:
                    x = layer(x)
            outs.append(x)
        return torch.stack(outs, 1)


def _conv_kwargs(arch: str, in_ch: int, N: int, block: int = 4, width: int = 64) -> tuple[dict, int]:
    """ConvNet arguments and the flattened feature size they give on an N×N input."""
    w = width
    if arch == "tiled":
        kw = dict(num_cells=[w, w, w], kernel_sizes=[3, block, 3], strides=[1, block, 1], paddings=[1, 0, 0],
                  activation_class=nn.ReLU)
    elif arch == "table1":
        kw = dict(num_cells=[w, w, w], kernel_sizes=3, strides=[1, 4, 4], paddings=1, activation_class=nn.ReLU)
    elif arch == "text":
        kw = dict(num_cells=[w, w, w, w], kernel_sizes=3, strides=[1, 1, 2, 2], paddings=1, activation_class=nn.ReLU)
    else:
        raise ValueError(f"network={arch!r} is unknown: choose one of {ARCHITECTURES}")
    side, n = N, len(kw["num_cells"])
    ks = kw["kernel_sizes"] if isinstance(kw["kernel_sizes"], list) else [kw["kernel_sizes"]] * n
    ps = kw["paddings"] if isinstance(kw["paddings"], list) else [kw["paddings"]] * n
    for k, st, p in zip(ks, kw["strides"], ps):
        side = (side + 2 * p - k) // st + 1
    return dict(in_features=in_ch, **kw), w * side * side


def _head_cells(arch: str) -> list[int]:
    return [] if arch == "table1" else [64]


def channel_scales(in_ch: int, aoi_max: int) -> list[float]:
    return [1 / 3, 1 / aoi_max, 1.0, 1.0, 1 / 3][:in_ch]


class DuelingHead(nn.Module):
    """Q = V + A − mean(A) over a trunk's features (Wang et al. 2016), two MLP streams.

    TorchRL's DuelingCnnDQNet / DuelingMlpDQNet bring their own trunks; this is the head alone, so
    that the tiled trunk stays as it is."""

    def __init__(self, in_features: int, n_actions: int, num_cells: list[int], norm: dict, atoms: int = 0):
        super().__init__()
        self.atoms = atoms  # > 0: a value and advantages per atom (C51's dueling head, as in Rainbow)
        self.value = MLP(in_features=in_features, out_features=max(atoms, 1), num_cells=num_cells,
                         activation_class=nn.ReLU, **norm)
        self.advantage = MLP(in_features=in_features, out_features=n_actions * max(atoms, 1), num_cells=num_cells,
                             activation_class=nn.ReLU, **norm)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        a, v = self.advantage(x), self.value(x)
        if self.atoms:  # [*, atoms, actions]
            a, v = a.unflatten(-1, (self.atoms, -1)), v.unsqueeze(-1)
        return v + a - a.mean(-1, keepdim=True)


def robot_qnet(arch: str, n_actions: int, aoi_max: int, N: int = 12, block: int = 4, width: int = 64,
               dueling: bool = False, layer_norm: bool = False, atoms: int = 0) -> nn.Module:
    """[*, 4, N, N] uint8 → [*, n_actions] Q-values, or with `atoms` > 0 [*, atoms, n_actions] logits
    of each action's return distribution (C51). `dueling` and `layer_norm` (tiled only) change the
    head: two streams, and LayerNorm on the trunk's features and after each hidden layer."""
    out = n_actions * max(atoms, 1)
    per_atom = [nn.Unflatten(-1, (atoms, n_actions))] if atoms else []
    if arch in ("mlp", "ego"):
        side = 2 * N - 1 if arch == "ego" else N
        layers = [ObsScale(channel_scales(4, aoi_max))] + ([EgoCentre(N)] if arch == "ego" else [])
        return RobotQNet(*layers, nn.Flatten(-3), MLP(in_features=4 * side * side, out_features=out,
                                                          num_cells=MLP_CELLS, activation_class=nn.ReLU), *per_atom)
    conv, flat = _conv_kwargs(arch, 4, N, block, width)
    cells = _head_cells(arch)
    if not (dueling or layer_norm):  # the paper's network, as every committed run has it
        head = [MLP(in_features=flat, out_features=out, num_cells=cells, activation_class=nn.ReLU), *per_atom]
    else:
        norm = dict(norm_class=nn.LayerNorm, norm_kwargs=[{"normalized_shape": c} for c in cells]) if layer_norm else {}
        head = ([nn.LayerNorm(flat)] if layer_norm else []) + (
            [DuelingHead(flat, n_actions, cells, norm, atoms)] if dueling else
            [MLP(in_features=flat, out_features=out, num_cells=cells, activation_class=nn.ReLU, **norm), *per_atom])
    net = RobotQNet(ObsScale(channel_scales(4, aoi_max), channels_last=True), ConvNet(**conv), *head)
    return net.to(memory_format=torch.channels_last)  # conv weights NHWC too (loaded weights keep it)


class SensorQNet(Precision, nn.Module):
    """[*, G, C, N, N] uint8 → [*, G, n_actions]: one network per agent, evaluated in one call; the
    buoys (C = 5), or a team's robots (C = 4, `robot.team_network`).

    TorchRL's multi-agent nets vmap over the G agents' stacked parameters (share_params=False), so
    the nine buoys of DJCC run as one batched forward. With share_params=True they share weights
    and a one-hot agent id is appended to the features so that each buoy can still specialise.
    """

    def __init__(self, arch: str, n_agents: int, n_actions: int, aoi_max: int, share_params: bool = False,
                 N: int = 12, block: int = 4, width: int = 64, channels: int = 5):
        super().__init__()
        if arch in ROBOT_ONLY:
            raise ValueError(f"sensors.network={arch!r} is for the robot only: choose one of "
                             f"{tuple(a for a in ARCHITECTURES if a not in ROBOT_ONLY)}")
        self.share_params, self.n_agents = share_params, n_agents
        self.scale = ObsScale(channel_scales(channels, aoi_max))
        extra = n_agents if share_params else 0
        if arch == "mlp":
            self.conv = nn.Flatten(-3)
            self.head = MultiAgentMLP(n_agent_inputs=channels * N * N + extra, n_agent_outputs=n_actions, n_agents=n_agents,
                                      centralized=False, share_params=share_params, depth=len(MLP_CELLS),
                                      num_cells=MLP_CELLS, activation_class=nn.ReLU)
            return
        conv, flat = _conv_kwargs(arch, channels, N, block, width)
        conv.pop("in_features")
        self.conv = GroupedMultiAgentConvNet(n_agents=n_agents, centralized=False, share_params=share_params,
                                             in_features=channels, **conv)
        self.head = MultiAgentMLP(n_agent_inputs=flat + extra, n_agent_outputs=n_actions, n_agents=n_agents,
                                  centralized=False, share_params=share_params, depth=len(_head_cells(arch)),
                                  num_cells=_head_cells(arch) or 1, activation_class=nn.ReLU)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        x = self.conv(self.scale(obs))
        if self.share_params:
            ids = torch.eye(self.n_agents, device=x.device).expand(*x.shape[:-1], self.n_agents)
            x = torch.cat([x, ids], -1)
        return self.head(x)
