"""The CP-POMDP world of Mason et al. as a TorchRL environment batched over B grids.

Two agent groups under nested keys (TorchRL's multi-agent convention):

    ("robot",   "observation")  uint8 [B, 4, N, N]     belief, AoI, robot one-hot, vessel one-hot
                                                       (1 + targets left with env.targets_left_in_obs)
    ("robot",   "action")       long  [B]              0..3 = (1,0), (-1,0), (0,1), (0,-1)
    ("robot",   "reward")       float [B, 1]           ρ on success, σ when χ holds, else 0
    ("sensors", "observation")  uint8 [B, G, 5, N, N]  the robot's 4 channels + the sensor's view
    ("sensors", "comm_slot")    bool  [B, G, 1]        this slot is a communication slot
    ("sensors", "action")       long  [B, G]           block 0..C-1 (centralized) or 0/1 (distributed)
    ("sensors", "reward")       float [B, G, 1]        per-slot share of the sensor reward (see below)
    ("episode", ...)            [B, 1]                 running n_step, success, return, transmissions,
                                                       collisions, deliveries: final values when done
    "slot"                      long  [B, 1]           k, the slot index of the observation

Timing (SPEC.md): all agents act on the observation at slot k; the move, the map change and the
delivery take effect together and show at k+1. Map dynamics run when (k+1) mod K_p = 0; sensor
actions are used only when k mod K_p = 0 and ignored otherwise.

The sensor reward of SPEC (at a communication slot k: the robot's rewards summed over
k..k+K_p-1, or -η for a buoy that transmitted into a collision) is emitted slot by slot: each
slot of the window carries the robot's reward, except for the colliders, who get -η at slot k and
0 for the rest of that window. Summed over a window it is exactly SPEC's value;
`SensorDecisionEnv` does that sum for sensor training.

The link under the channel (env.link, channels/link.py) may lose or delay the delivered blocks;
the default is the paper's ideal link, and the episode keys `lost` and `delayed` exist only with
another one.

Observations are uint8: 2.3 kB per robot observation instead of 9.2 kB in float32, which is what
bounds both the step and the replay buffer; networks convert and normalise on the way in.

`backend`: the slot below (`_step`, `_reset_tensors`) is the reference, tensor ops on any device;
`backend="fused"` runs the same slot as C++ loops over the grids on the CPU (`fused/step.cpp`,
bit-identical, tests/test_env_fused.py); "auto" (the default) takes the fused step on the CPU.
Rows stepped after they are done stay frozen (no reward, no counters) until reset.
"""

from __future__ import annotations

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from . import fused
from .channels import CHANNELS
from .channels.link import Link, receive_late
from .config import EnvConfig
from .grid import FREE, OBSTACLE, UNKNOWN, Grid
from .scenarios import SCENARIOS
from .scenarios.base import same_cell
from .checks import check_action
from .slot_end import close_slot

LINK_SEED = 0x4C494E4B  # the link's generator: the env's seed XOR this


class CPPOMDPEnv(EnvBase):
    batch_locked = True

    # The state tensors a slot replaces (plain tensors, never parameters, buffers or modules). Setting
    # them bypasses nn.Module.__setattr__'s registry lookups: ~13 sets a slot, ~50 us at B = 4096.
    _SLOT_STATE = frozenset({"pos", "vessel", "k", "map", "obs", "terminated", "truncated", "window_collided",
                             "ep_return", "ep_tx", "ep_coll", "ep_deliv", "ep_lost", "ep_delayed"})

    def __setattr__(self, name, value):
        if name in CPPOMDPEnv._SLOT_STATE:
            self.__dict__[name] = value
        else:
            super().__setattr__(name, value)

    def __init__(
        self,
        config: EnvConfig | None = None,
        num_envs: int = 1,
        device: str | torch.device = "cpu",
        seed: int | None = None,
        record_heatmaps: bool = False,
        backend: str = "auto",
        **env_kwargs,
    ):
        if config is not None and env_kwargs:
            raise ValueError(f"pass either config or keyword arguments, not both: {sorted(env_kwargs)}")
        cfg = config.validate() if config is not None else EnvConfig.from_kwargs(**env_kwargs)
        if not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs={num_envs!r} is invalid: must be an integer >= 1")
        # Before any work: a bad value raises here. The fused step knows only the built-in classes.
        if cfg.n_robots != 1:
            raise ValueError(f"env.n_robots={cfg.n_robots}: CPPOMDPEnv has one robot; several run in TeamEnv "
                             "(envs.make_env picks the env for a config)")
        builtin = fused.supports(SCENARIOS[cfg.task], CHANNELS[cfg.channel], cfg.link, cfg.n_targets)
        backend = fused.resolve(backend, device, builtin)
        super().__init__(batch_size=torch.Size([num_envs]), device=torch.device(device))
        self.cfg, self.B, self.backend = cfg, num_envs, backend
        self._kernels = fused.load() if backend == "fused" else None
        dev = self.device
        self.grid = Grid(cfg.N, cfg.blocks_per_side, cfg.v_l, dev)
        self.scenario = SCENARIOS[cfg.task](cfg, self.grid, num_envs)
        self.channel = CHANNELS[cfg.channel](cfg, self.grid, num_envs)
        self.link = Link(cfg.link, num_envs, cfg.block**2, dev) if cfg.link.active else None  # None: ideal
        self.G = cfg.n_sensors
        self.rng = torch.Generator(device=dev)
        # The link draws from a generator of its own: a lossy link leaves the world's random draws
        # (starts, drift) as they are, so runs that differ only in env.link see the same maps.
        self.link_rng = torch.Generator(device=dev)
        self._set_seed(seed)
        self.record_heatmaps = record_heatmaps
        self._alloc_state()
        self.reset_heatmaps()
        self._make_specs()

    # ------------------------------------------------------------------ state
    # Maps are kept flat, [B, N*N] over cell ids y*N + x, so that sensing and delivery scatter a
    # few cell ids per grid instead of masking whole maps. The belief and the AoI live in the
    # observation buffer itself (`self.obs`, [B, G, 5, N*N], sensor 0's channels 0 and 1): each
    # step writes a fresh buffer from the previous one and never touches a buffer it returned, so
    # outputs can alias the state without copies.
    def _alloc_state(self):
        B, N2, G, dev = self.B, self.cfg.N**2, self.G, self.device
        z = lambda *s, dtype=torch.long: torch.zeros(*s, dtype=dtype, device=dev)  # noqa: E731
        self.pos = z(B, 2)  # robot (x, y)
        self.vessel = z(B, 2)  # (x_f, N-1)
        self.k = z(B)
        self.map = torch.full((B, N2), FREE, dtype=torch.uint8, device=dev)
        self.obs = z(B, G, 5, N2, dtype=torch.uint8)
        self.obs[:, 0, 1] = self.cfg.aoi_max
        self.terminated = torch.ones(B, dtype=torch.bool, device=dev)  # nothing started yet
        self.truncated = z(B, dtype=torch.bool)
        self.window_collided = z(B, G, dtype=torch.bool)
        self.ep_return = z(B, dtype=torch.float32)
        self.ep_tx, self.ep_coll, self.ep_deliv = z(B), z(B), z(B)
        self.ep_lost, self.ep_delayed = z(B), z(B)  # the link's counters (episode keys only with a link)
        self._rows = torch.arange(B, device=dev)
        self._batch_B, self._batch_BG = torch.Size([B]), torch.Size([B, G])
        # Placeholders for the fused step's arguments a task does not have.
        self._none_long, self._none_u8 = z(0), z(0, dtype=torch.uint8)
        self._none_bool = z(0, dtype=torch.bool)

    @property
    def belief(self) -> torch.Tensor:
        """M̂ [B, N*N] uint8 (a view of the current observation)."""
        return self.obs[:, 0, 0]

    @property
    def aoi(self) -> torch.Tensor:
        """Δ [B, N*N] uint8, capped at aoi_max (a view of the current observation)."""
        return self.obs[:, 0, 1]

    def reset_heatmaps(self):
        N, C = self.cfg.N, self.cfg.C
        self.heat_visits = torch.zeros(N * N, dtype=torch.float64, device=self.device)
        self.heat_blocks = torch.zeros(C, dtype=torch.float64, device=self.device)
        self.heat_by_robot_block = torch.zeros(C, C, dtype=torch.float64, device=self.device)

    def heatmaps(self) -> dict[str, torch.Tensor]:
        """Robot-location counts [N, N] (row 0 = bottom), delivered-block counts [C] and the same
        deliveries by the block the robot was in when the block was sent [C robot, C delivered]
        so far: the diagonal is what CC would have sent, a spread row a sender that ignores the robot."""
        return {"visits": self.heat_visits.view(self.cfg.N, self.cfg.N).clone(), "blocks": self.heat_blocks.clone(),
                "blocks_by_robot_block": self.heat_by_robot_block.clone()}

    def _count_deliveries(self, sent_from: torch.Tensor, block: torch.Tensor):
        """Heatmap counts of this slot's deliveries `block` [B] (-1: none), sent while the robot was at
        `sent_from` [B, 2] (the position in the senders' observation, before the move)."""
        C, hit = self.cfg.C, block >= 0
        self.heat_blocks += torch.bincount(block[hit], minlength=C)
        robot_block = self.grid.block_of_cell[self.grid.cell_id(sent_from[hit])]
        self.heat_by_robot_block += torch.bincount(robot_block * C + block[hit], minlength=C * C).view(C, C)

    @property
    def done(self) -> torch.Tensor:
        return self.terminated | self.truncated

    # The per-grid state a slot reads, beside the scenario's STATE (the random generators are not
    # in it: a replay draws from its own, see SensorDecisionEnv's difference credit).
    _GRID_STATE = ("pos", "vessel", "k", "map", "obs", "terminated", "truncated", "window_collided",
                   "ep_return", "ep_tx", "ep_coll", "ep_deliv")

    def snapshot(self, rows: torch.Tensor) -> dict[str, torch.Tensor]:
        """Copies of the state of grids `rows` (a LongTensor, repeats allowed), for `restore` into an
        env with one grid per entry: a replay of those grids from this slot on."""
        if self.link is not None:
            raise ValueError("a snapshot covers the ideal link only: env.link keeps state of its own")
        state = {name: getattr(self, name)[rows] for name in self._GRID_STATE}
        state.update({f"scenario.{name}": getattr(self.scenario, name)[rows] for name in self.scenario.STATE})
        return state

    def restore(self, state: dict[str, torch.Tensor]) -> TensorDict:
        """Sets every grid's state from a `snapshot` of as many grids; returns their observation."""
        n = state["pos"].shape[0]
        if n != self.B or set(state) != {*self._GRID_STATE, *(f"scenario.{s}" for s in self.scenario.STATE)}:
            raise ValueError(f"a snapshot of {n} grids with keys {sorted(state)} does not fit this env of {self.B}")
        for name, value in state.items():
            if name.startswith("scenario."):
                setattr(self.scenario, name[len("scenario."):], value.clone())
            else:
                setattr(self, name, value.clone())
        return self._wrap()

    # ------------------------------------------------------------------ specs
    def _make_specs(self):
        B, N, G, cfg = self.B, self.cfg.N, self.G, self.cfg
        top = max(3, cfg.aoi_max)
        flag = lambda *s: Categorical(2, shape=s, dtype=torch.bool, device=self.device)  # noqa: E731
        count = lambda: Unbounded(shape=(B, 1), dtype=torch.long, device=self.device)  # noqa: E731
        self.full_observation_spec = Composite(
            robot=Composite(
                observation=Bounded(0, top, shape=(B, 4, N, N), dtype=torch.uint8, device=self.device),
                shape=(B,),
            ),
            sensors=Composite(
                observation=Bounded(0, top, shape=(B, G, 5, N, N), dtype=torch.uint8, device=self.device),
                comm_slot=flag(B, G, 1),
                shape=(B, G),
            ),
            episode=Composite(
                n_step=count(), success=flag(B, 1), transmissions=count(), collisions=count(),
                deliveries=count(), shape=(B,),
                **{"return": Unbounded(shape=(B, 1), device=self.device)},
                **({"lost": count(), "delayed": count()} if self.link is not None else {}),
            ),
            slot=count(),
            shape=(B,),
        )
        self.full_action_spec = Composite(
            robot=Composite(action=Categorical(4, shape=(B,), device=self.device), shape=(B,)),
            sensors=Composite(
                action=Categorical(cfg.sensor_actions, shape=(B, G), device=self.device), shape=(B, G)
            ),
            shape=(B,),
        )
        self.full_reward_spec = Composite(
            robot=Composite(reward=Unbounded(shape=(B, 1), device=self.device), shape=(B,)),
            sensors=Composite(reward=Unbounded(shape=(B, G, 1), device=self.device), shape=(B, G)),
            shape=(B,),
        )
        self.full_done_spec = Composite(
            done=flag(B, 1), terminated=flag(B, 1), truncated=flag(B, 1), shape=(B,)
        )

    # ------------------------------------------------------------------ dynamics
    def _set_seed(self, seed: int | None):
        self.rng.manual_seed(0 if seed is None else int(seed))
        self.link_rng.manual_seed((0 if seed is None else int(seed)) ^ LINK_SEED)

    def _next_obs(self, reset_rows: torch.Tensor | None = None) -> torch.Tensor:
        """A fresh observation buffer holding the belief and AoI carried over from the last slot:
        aged by one slot, or, on the `reset_rows` grids, unknown with the AoI at its cap."""
        B, G, N2, cap = self.B, self.G, self.cfg.N**2, self.cfg.aoi_max
        obs = torch.empty(B, G, 5, N2, dtype=torch.uint8, device=self.device)
        belief, aoi = obs[:, 0, 0], obs[:, 0, 1]
        if reset_rows is None:
            belief.copy_(self.belief)
            torch.clamp(self.aoi, max=cap - 1, out=aoi).add_(1)
        else:  # index_fill_ over a few rows, not masked_fill_ over all of them (20x at B=4096)
            belief.copy_(self.belief).index_fill_(0, reset_rows, UNKNOWN)
            aoi.copy_(self.aoi).index_fill_(0, reset_rows, cap)
        return obs

    def _sense_and_receive(self, obs: torch.Tensor, delivered: torch.Tensor | None,
                           rows: torch.Tensor | None = None):
        """Belief/AoI at the new slot, in place in `obs`: the FOV and the delivered cells become
        the true map with AoI 0. `delivered` [B, m] cell ids (-1: none) or None for the whole map;
        `rows` (a LongTensor) limits the update to those grids (at reset)."""
        belief, aoi = obs[:, 0, 0], obs[:, 0, 1]
        if delivered is None:  # the oracle channel: M̂ = M, Δ = 0
            if rows is None:
                belief.copy_(self.map)
                aoi.zero_()
            else:
                belief[rows] = self.map[rows]
                aoi[rows] = 0
            return
        pos = self.pos if rows is None else self.pos[rows]
        here = self.grid.cell_id(pos)
        cells = self.grid.fov_cells[here]
        if delivered.shape[1]:
            cells = torch.cat([cells, delivered if rows is None else delivered[rows]], 1)
        # Padding and "nothing delivered" point at the robot's own cell, which is refreshed anyway.
        cells = torch.where(cells >= 0, cells, here[:, None])
        if rows is None:
            belief.scatter_(1, cells, self.map.gather(1, cells))
            # A tensor of zeros, not the scalar 0: ATen's scalar scatter is 3x slower here.
            aoi.scatter_(1, cells, torch.zeros_like(cells, dtype=torch.uint8))
        else:
            r = rows[:, None]
            belief[r, cells] = self.map[r, cells]
            aoi[r, cells] = 0

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        # What an earlier output may alias (observation buffer, k, counters, flags) is replaced, never
        # written in place; robot, vessel, map and task state are not aliased by any output.
        B, N, dev = self.B, self.cfg.N, self.device
        mask = None if tensordict is None else tensordict.get("_reset", None)
        mask = torch.ones(B, dtype=torch.bool, device=dev) if mask is None else mask.reshape(B).to(dev)
        if self.backend == "fused":
            self._reset_fused(mask)
        else:
            self._reset_tensors(mask, mask.nonzero().squeeze(-1))
        if self.record_heatmaps:
            self.heat_visits += torch.bincount(self.grid.cell_id(self.pos[mask]), minlength=N * N)
        return self._wrap() if self.backend == "fused" else self._observe()

    def _reset_tensors(self, mask: torch.Tensor, rows: torch.Tensor):
        B, N, dev = self.B, self.cfg.N, self.device
        n = rows.numel()
        start_x = torch.randint(N, (n,), generator=self.rng, device=dev)
        vessel_x = torch.randint(N, (n,), generator=self.rng, device=dev)
        self.pos = self.pos.index_put((rows,), torch.stack([start_x, torch.zeros_like(start_x)], -1))
        self.vessel = self.vessel.index_put((rows,), torch.stack([vessel_x, torch.full_like(vessel_x, N - 1)], -1))
        self.scenario.reset(rows, self.pos, self.rng)
        self.scenario.visit(self.pos, mask)  # a target drawn on the robot's start cell is visited
        keep = ~mask
        self.k, self.ep_tx, self.ep_coll, self.ep_deliv = (t * keep for t in (self.k, self.ep_tx, self.ep_coll, self.ep_deliv))
        if self.link is not None:
            self.link.reset(rows, self.link_rng)
            self.ep_lost, self.ep_delayed = self.ep_lost * keep, self.ep_delayed * keep
        self.ep_return = self.ep_return * keep
        self.terminated, self.truncated = self.terminated & keep, self.truncated & keep
        self.window_collided = self.window_collided & keep[:, None]
        self.map = self.map.index_copy(0, rows, self.scenario.true_map(self.grid.cell_id(self.pos))[rows])
        obs = self._next_obs(reset_rows=rows)
        whole_map = self.channel.whole_map
        self._sense_and_receive(obs, None if whole_map else self.pos.new_empty(B, 0), rows=rows)
        self.obs = obs

    def _reset_fused(self, mask: torch.Tensor):
        """`_reset_tensors` in one C++ loop, with the same random draws in the same order."""
        cfg, a = self.cfg, self._fused_args()
        (self.k, self.terminated, self.truncated, self.ep_return, self.ep_tx, self.ep_coll, self.ep_deliv,
         self.obs) = self._kernels.fused_reset(
            mask.contiguous(), self.rng, self.pos, self.vessel, self.k, self.terminated, self.truncated,
            self.ep_return, self.ep_tx, self.ep_coll, self.ep_deliv, self.window_collided, self.map, self.obs,
            a["wall_of_row"], a["openings"], a["walls"], a["targets"], a["active"], self.grid.fov_cells, cfg.N,
            a["task"], a["T"], a["channel"], cfg.blocks_per_side, cfg.aoi_max, cfg.targets_left_in_obs,
            cfg.robot_cell_stays_free)

    def _fused_args(self) -> dict:
        """The task state and codes the C++ loops take (empty tensors for what the task lacks)."""
        cfg, sc = self.cfg, self.scenario
        debris = cfg.task == "debris"
        return {
            "task": 0 if debris else 1, "T": 0 if debris else cfg.n_targets,
            "channel": ("centralized", "distributed", "oracle").index(cfg.channel),
            "openings": sc.openings if debris else self._none_long, "walls": sc.walls if debris else self._none_u8,
            "wall_of_row": sc.wall_of_row if debris else self._none_long,
            "targets": self._none_long if debris else sc.targets, "active": self._none_bool if debris else sc.active,
        }

    def checked_action(self, key: tuple[str, str], action: torch.Tensor | None) -> torch.Tensor:
        """`action` of `key` ("robot" or "sensors") as a long tensor, or a ValueError naming the key.

        Called before the step changes anything, for both backends alike: a rejected step leaves the
        env as it was, and no backend reads a bad index its own way (the tensor step would take -1
        as the last move or block, the distributed channel any value but 1 as silence)."""
        shape, n = ((self.B,), 4) if key[0] == "robot" else ((self.B, self.G), self.cfg.sensor_actions)
        return check_action(key, action, shape, n)

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        action = self.checked_action(("robot", "action"), tensordict.get(("robot", "action"), None))
        sensor_action = self.checked_action(("sensors", "action"), tensordict.get(("sensors", "action"), None))
        if self.backend == "fused":
            return self._step_fused(action, sensor_action)
        cfg, grid = self.cfg, self.grid
        live = ~self.done
        comm = live & (self.k % cfg.K_p == 0)
        sent_from = self.pos  # replaced, not written, by the move

        # 1. The move, against the map of slot k.
        attempted = self.pos + grid.moves[action]
        inside = grid.inside(attempted)
        entering = self.map.gather(1, grid.cell_id(attempted.clamp(0, cfg.N - 1))[:, None]).squeeze(1)
        entering = torch.where(inside, entering, torch.zeros_like(entering))  # UNKNOWN off the map
        chi = self.scenario.progress(self.pos, attempted, action, self.vessel, entering)
        moved = live & inside & (entering != OBSTACLE)
        if cfg.chi_move == "executed":
            chi = chi & moved
        chi_net = chi.float()
        if cfg.retreat_penalty:  # χ of the reverse move from the new cell, in the same slot-k state
            here = self.map.gather(1, grid.cell_id(self.pos)[:, None]).squeeze(1)
            back = self.scenario.progress(attempted, self.pos, action ^ 1, self.vessel, here)  # MOVES pairs ±
            chi_net = chi_net - (moved & back).float()
        self.pos = torch.where(moved[:, None], attempted, self.pos)
        self.scenario.visit(self.pos, live)
        success = live & self.scenario.complete() & same_cell(self.pos, self.vessel)
        sigma = cfg.sigma * (1 + self.scenario.stage(self.pos)) if cfg.sigma_schedule == "progress" else cfg.sigma
        reward = torch.where(success, cfg.rho, torch.where(live, sigma * chi_net, 0.0)).float()

        # 2. The map of slot k+1.
        self.k = self.k + live.long()
        drift = live & ~success & (self.k % cfg.K_p == 0)
        self.scenario.drift(drift, self.rng)
        self.scenario.visit(self.pos, drift)  # a target that drifts onto the robot is visited
        self.map = self.scenario.true_map(grid.cell_id(self.pos))

        # 3. The channel, then the robot's own sensing.
        d = self.channel.deliver(sensor_action, comm)
        obs = self._next_obs()
        got_through = d.block  # the blocks the heatmap counts: all the channel delivered, less the lost
        if self.link is None:
            self._sense_and_receive(obs, d.cells)
        else:  # loss and delay (channels/link.py)
            cells, values, age, lost, sent = self.link.transmit(d.cells, comm, self.map, self.link_rng)
            if values is not None:
                # the robot's maps (obs[:, 0, :2] are views of them); its FOV is sensed after this
                receive_late(obs[:, 0, 0], obs[:, 0, 1], cells, values, age, grid.cell_id(self.pos)[:, None])
                cells = cells[:, :0]
            self._sense_and_receive(obs, cells)
            self.ep_lost = self.ep_lost + lost.long()
            self.ep_delayed = self.ep_delayed + ((sent & ~lost).long() if self.cfg.link.delay else 0)
            got_through = torch.where(lost, -1, d.block)
        if not bool(live.all()):  # rare under a collector: done rows reset at once. They stay frozen.
            frozen = (~live).nonzero().squeeze(-1)
            obs[frozen, 0, :2] = self.obs[frozen, 0, :2]
        self.obs = obs

        # 4. Sensor reward shares and episode counters.
        sensor_reward = close_slot(self, d, comm, live, reward, success)
        if self.record_heatmaps:
            self.heat_visits += torch.bincount(grid.cell_id(self.pos[live]), minlength=cfg.N**2)
            self._count_deliveries(sent_from, got_through)

        return self._observe(reward[:, None], sensor_reward[..., None])

    def _step_fused(self, action: torch.Tensor, sensor_action: torch.Tensor) -> TensorDictBase:
        """The same slot as `_step`, as one C++ call (envs/fused/step.cpp) that draws the drift's
        random numbers from `self.rng` as `_step` draws them; the actions are already checked."""
        cfg, a = self.cfg, self._fused_args()
        action, sensor_action = action.contiguous(), sensor_action.contiguous()
        sent_from = self.pos.clone() if self.record_heatmaps else None  # the kernel moves the robot in place
        (reward, sensor_reward, self.k, self.terminated, self.truncated, self.ep_return, self.ep_tx, self.ep_coll,
         self.ep_deliv, self.obs, live, block) = self._kernels.fused_step(
            action, sensor_action, self.rng, self.scenario.drifter.cdf, self.pos, self.vessel, self.k,
            self.terminated, self.truncated, self.ep_return, self.ep_tx, self.ep_coll, self.ep_deliv,
            self.window_collided, self.map, self.obs, a["wall_of_row"], a["openings"], a["walls"], a["targets"],
            a["active"], self.grid.fov_cells, self.grid.block_cells, cfg.N, cfg.K, cfg.K_p, a["task"], a["T"],
            a["channel"], cfg.blocks_per_side, cfg.aoi_max, cfg.targets_left_in_obs, cfg.robot_cell_stays_free,
            cfg.retreat_penalty, cfg.chi_move == "executed", cfg.sigma_schedule == "progress", cfg.rho, cfg.sigma,
            cfg.eta)
        if self.record_heatmaps:
            self.heat_visits += torch.bincount(self.grid.cell_id(self.pos[live]), minlength=cfg.N**2)
            self._count_deliveries(sent_from, block)
        return self._wrap(reward, sensor_reward)

    # ------------------------------------------------------------------ outputs
    def _observe(self, robot_reward=None, sensor_reward=None) -> TensorDict:
        """Completes the fresh buffer `self.obs` (one-hots, sensor views) and wraps the outputs."""
        B, G, N = self.B, self.G, self.cfg.N
        N2 = N * N
        # One buffer for both groups: the robot's observation is a view of sensor 0's first four
        # channels (belief and AoI are already there), so each step writes the shared channels once
        # (plus once per extra buoy).
        sensors = self.obs
        sensors[:, 0, 2:4].zero_()
        # One-hots by writing B ones at flat offsets: far cheaper than comparing all N*N cells.
        flat, rows = sensors.view(B, -1), self._rows
        flat[rows, 2 * N2 + self.grid.cell_id(self.pos)] = 1
        vessel = 1 + self.scenario.remaining().to(torch.uint8) if self.cfg.targets_left_in_obs else 1
        flat[rows, 3 * N2 + self.grid.cell_id(self.vessel)] = vessel
        if G > 1:
            sensors[:, 1:, :4] = sensors[:, :1, :4]
        sensors[:, :, 4] = self.channel.views(self.map)
        return self._wrap(robot_reward, sensor_reward)

    def _wrap(self, robot_reward=None, sensor_reward=None) -> TensorDict:
        """The outputs of both groups, as views of the completed buffer `self.obs`, with the done
        flags and (after a step) the rewards."""
        B, G, N = self.B, self.G, self.cfg.N
        sensors, n_step = self.obs, self.k.unsqueeze(1)
        done, comm = self.done, self.k % self.cfg.K_p == 0
        robot = {"observation": sensors[:, 0, :4].view(B, 4, N, N)}
        sensor = {
            "observation": sensors.view(B, G, 5, N, N),
            "comm_slot": comm.view(B, 1, 1).expand(B, G, 1),
        }
        if robot_reward is not None:
            robot["reward"], sensor["reward"] = robot_reward, sensor_reward
        # TensorDict._new_unsafe skips the per-entry validation and device moves of TensorDict(...),
        # ~0.3 ms a call at B = 4096: every entry here is made by this env with its spec's shape,
        # dtype and device (tests/test_env_specs.py checks them against the specs).
        td, dev, bB = TensorDict._new_unsafe, self.device, self._batch_B
        episode = {
            "n_step": n_step, "success": self.terminated.unsqueeze(1), "return": self.ep_return.unsqueeze(1),
            "transmissions": self.ep_tx.unsqueeze(1), "collisions": self.ep_coll.unsqueeze(1),
            "deliveries": self.ep_deliv.unsqueeze(1),
        }
        if self.link is not None:
            episode["lost"], episode["delayed"] = self.ep_lost.unsqueeze(1), self.ep_delayed.unsqueeze(1)
        return td({
            "robot": td(robot, bB, dev, nested=False),
            "sensors": td(sensor, self._batch_BG, dev, nested=False),
            "episode": td(episode, bB, dev, nested=False),
            "slot": n_step.clone(),
            "done": done.unsqueeze(1),
            "terminated": self.terminated.unsqueeze(1),
            "truncated": self.truncated.unsqueeze(1),
        }, bB, dev, nested=False)

    def _step_proc_data(self, next_tensordict_out):
        # TorchRL's version reshapes rewards and fills in missing done keys; `_wrap` emits every key
        # with its spec's shape (tests/test_env_specs.py), so only the optional type checks remain.
        if self.run_type_checks:
            return super()._step_proc_data(next_tensordict_out)
        return next_tensordict_out

    def _reset_proc_data(self, tensordict, tensordict_reset):
        # `_reset` returns every grid's observation (the grids not reset get their current one) and
        # all three done keys, false on the reset grids (tests/test_env_reset_seed.py), so the masked
        # merge TorchRL does after a partial reset (a `where` over every entry, written into the
        # input's tensors) is replaced by a plain update: no copy, and no write into tensors a
        # caller may still hold. TorchRL's done-after-reset check runs with env.run_type_checks.
        if self.run_type_checks:
            self._reset_check_done(tensordict, tensordict_reset)
        if tensordict is None:
            return tensordict_reset
        tensordict.pop("_reset", None)
        return tensordict.update(tensordict_reset)
