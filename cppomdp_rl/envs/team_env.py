"""Several robots on one grid (env.n_robots = L >= 1), batched over B grids: the CP-POMDP's
distributed perception with a team of robots (docs/model.md, "Several robots").

The scenarios and channels are the single-robot env's; what a team adds is written here:

    ("robot",   "observation")  uint8 [B, L, 4, N, N]  own belief, own AoI, positions (1: itself,
                                                       2: a teammate), vessel (1 + targets left with
                                                       env.targets_left_in_obs)
    ("robot",   "action")       long  [B, L]           a move; with env.robots_send="learned", move + 4·send
    ("robot",   "reward")       float [B, L, 1]        ρ to every robot on the team's success, else
                                                       σ·χ of its own move while it is out
    ("robot",   "docked")       bool  [B, L, 1]        back on the vessel with the task done
    ("sensors", "observation")  uint8 [B, G, 5, N, N]  the team's freshest belief and its AoI, robot
                                                       l's cell holding l + 1, the vessel, the view
    ("sensors", "reward")       float [B, G, 1]        the team's reward (the robots' sum), shared
                                                       as in the single-robot env
    ("episode", "robot_n_step") long  [B, L]           the slot each robot docked (the last slot if never)
    ("episode", "robot_docked") bool  [B, L]           whether it docked
    ("episode", "robot_targets") long [B, L]           the targets it visited (muling)
    ("episode", "robot_...")    long  [B, L]           with robots that send (env.robots_send): its
                                                       communication slots, transmissions, deliveries,
                                                       and news (RobotSenders.COUNTERS)

The rules a team needs (one robot: exactly the single-robot env, tests/test_team_env.py):
- Robots start on distinct cells of the bottom row. They are solid: a move into a cell another
  robot holds at slot k, or into the cell another robot also moves into, fails as a move into an
  obstacle does. The vessel's cell holds any number of them.
- Every robot keeps its own belief and AoI, senses its own field of view, and receives every block
  the channel delivers (a broadcast: the acoustic channel reaches the whole team), or with
  env.delivery="scheduled" only the robot a central scheduler addresses: the one out on the mission
  nearest the block.
- With env.robots_send, a robot out on the mission may also broadcast its own view on the buoys'
  collision channel (channels/robot_senders.py); a learned sender pays η for each collision it is
  in, as a buoy does (its reward only: the buoys' and the episode's return carry the task reward).
- A target is visited by whichever robot reaches it. A robot that reaches the vessel once every
  target is visited docks: it stays there and acts no more. The episode succeeds, and ends, when
  the last robot docks; N_step is that slot.

The link under the channel (env.link) is one per grid: a message lost is lost to the whole team,
and a delayed one reaches every robot d slots late, replacing only what each robot knows no more
recently (as for one robot). Tensor ops only (no fused backend), on any device.
"""

from __future__ import annotations

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from .channels import CHANNELS
from .channels.link import Link, receive_late
from .channels.robot_senders import RobotSenders
from .config import EnvConfig
from .cppomdp_env import LINK_SEED, CPPOMDPEnv
from .grid import FREE, OBSTACLE, UNKNOWN, Grid
from .scenarios import SCENARIOS
from .scenarios.base import same_cell
from .checks import check_action
from .slot_end import close_slot


class TeamEnv(EnvBase):
    batch_locked = True

    def __init__(self, config: EnvConfig | None = None, num_envs: int = 1, device: str | torch.device = "cpu",
                 seed: int | None = None, record_heatmaps: bool = False, backend: str = "torch", **env_kwargs):
        if config is not None and env_kwargs:
            raise ValueError(f"pass either config or keyword arguments, not both: {sorted(env_kwargs)}")
        cfg = config.validate() if config is not None else EnvConfig.from_kwargs(**env_kwargs)
        if not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs={num_envs!r} is invalid: must be an integer >= 1")
        if backend not in ("torch", "auto"):
            raise ValueError(f"backend={backend!r}: several robots run on the tensor step only ('torch' or 'auto')")
        super().__init__(batch_size=torch.Size([num_envs]), device=torch.device(device))
        self.cfg, self.B, self.L, self.G, self.backend = cfg, num_envs, cfg.n_robots, cfg.n_sensors, "torch"
        self.grid = grid = Grid(cfg.N, cfg.blocks_per_side, cfg.v_l, self.device)
        self.scenario, self.channel = SCENARIOS[cfg.task](cfg, grid, num_envs), CHANNELS[cfg.channel](cfg, grid, num_envs)
        self.senders = (None if cfg.robots_send == "never" else
                        RobotSenders(cfg.robots_send, cfg.robot_send_p, self.channel, grid, self.device))
        m = cfg.block**2 + (grid.fov_cells.shape[1] if self.senders is not None else 0)  # cells a slot delivers
        self.link = Link(cfg.link, num_envs, m, self.device) if cfg.link.active else None  # None: ideal
        self.record_heatmaps = record_heatmaps
        self.rng, self.link_rng = torch.Generator(device=self.device), torch.Generator(device=self.device)
        self._set_seed(seed)
        for build in (self._alloc_state, self.reset_heatmaps, self._make_specs):
            build()

    # ------------------------------------------------------------------ state
    def _alloc_state(self):
        B, L, N2, G, dev = self.B, self.L, self.cfg.N**2, self.G, self.device
        z = lambda *s, dtype=torch.long: torch.zeros(*s, dtype=dtype, device=dev)  # noqa: E731
        self.pos, self.vessel, self.k = z(B, L, 2), z(B, 2), z(B)
        self.map = torch.full((B, N2), FREE, dtype=torch.uint8, device=dev)
        self.belief = z(B, L, N2, dtype=torch.uint8)
        self.aoi = torch.full((B, L, N2), self.cfg.aoi_max, dtype=torch.uint8, device=dev)
        self.docked, self.docked_at = z(B, L, dtype=torch.bool), z(B, L)
        self.ep_targets = z(B, L)  # targets each robot visited this episode: do the robots split them?
        self.terminated = torch.ones(B, dtype=torch.bool, device=dev)  # nothing started yet
        self.truncated = z(B, dtype=torch.bool)
        self.window_collided = z(B, G, dtype=torch.bool)
        self.ep_return = z(B, dtype=torch.float32)
        self.ep_tx, self.ep_coll, self.ep_deliv = z(B), z(B), z(B)
        self.ep_lost, self.ep_delayed = z(B), z(B)  # the link's counters (episode keys only with a link)
        self.send_counts = {k: z(B, L) for k in (RobotSenders.COUNTERS if self.senders is not None else ())}
        self._others = ~torch.eye(L, dtype=torch.bool, device=dev)  # [L, L]: robot pairs l != m

    # The done flags and the heatmaps are the single-robot env's: visits count every robot's cell, and
    # a delivery counts once per robot out on the mission, by the block that robot was in when it was sent.
    done = CPPOMDPEnv.done
    reset_heatmaps = CPPOMDPEnv.reset_heatmaps
    heatmaps = CPPOMDPEnv.heatmaps

    def _set_seed(self, seed: int | None):
        self.rng.manual_seed(0 if seed is None else int(seed))
        self.link_rng.manual_seed((0 if seed is None else int(seed)) ^ LINK_SEED)
        if self.senders is not None:
            self.senders.seed(seed)

    # ------------------------------------------------------------------ specs
    def _make_specs(self):
        B, L, N, G, cfg, dev = self.B, self.L, self.cfg.N, self.G, self.cfg, self.device
        top = max(3, cfg.aoi_max, L + 1)
        flag = lambda *s: Categorical(2, shape=s, dtype=torch.bool, device=dev)  # noqa: E731
        count = lambda *s: Unbounded(shape=s or (B, 1), dtype=torch.long, device=dev)  # noqa: E731
        self.full_observation_spec = Composite(
            robot=Composite(observation=Bounded(0, top, shape=(B, L, 4, N, N), dtype=torch.uint8, device=dev),
                            docked=flag(B, L, 1), shape=(B, L)),
            sensors=Composite(observation=Bounded(0, top, shape=(B, G, 5, N, N), dtype=torch.uint8, device=dev),
                              comm_slot=flag(B, G, 1), shape=(B, G)),
            episode=Composite(n_step=count(), success=flag(B, 1), transmissions=count(), collisions=count(),
                              deliveries=count(), robot_n_step=count(B, L), robot_docked=flag(B, L),
                              robot_targets=count(B, L), shape=(B,),
                              **{k: count(B, L) for k in self.send_counts},
                              **({"lost": count(), "delayed": count()} if self.link is not None else {}),
                              **{"return": Unbounded(shape=(B, 1), device=dev)}),
            slot=count(), shape=(B,),
        )
        self.full_action_spec = Composite(
            robot=Composite(action=Categorical(cfg.robot_actions, shape=(B, L), device=dev), shape=(B, L)),
            sensors=Composite(action=Categorical(cfg.sensor_actions, shape=(B, G), device=dev), shape=(B, G)),
            shape=(B,),
        )
        self.full_reward_spec = Composite(
            robot=Composite(reward=Unbounded(shape=(B, L, 1), device=dev), shape=(B, L)),
            sensors=Composite(reward=Unbounded(shape=(B, G, 1), device=dev), shape=(B, G)),
            shape=(B,),
        )
        self.full_done_spec = Composite(done=flag(B, 1), terminated=flag(B, 1), truncated=flag(B, 1), shape=(B,))

    # ------------------------------------------------------------------ dynamics
    def _sense(self, delivered: torch.Tensor | None, rows: torch.Tensor | None = None):
        """Every robot's belief and AoI at the new slot: its field of view and the `delivered` cells
        [B, m] (-1: none; None: the whole map) show the true map with AoI 0 (on `rows` only, at reset)."""
        r = slice(None) if rows is None else rows
        if delivered is None:  # the oracle channel: every robot sees the true map
            self.belief[r] = self.map[r, None]
            self.aoi[r] = 0
            return
        pos = self.pos[r]
        here = self.grid.cell_id(pos)  # [n, L]
        cells = self.grid.fov_cells[here]  # [n, L, F]
        if delivered.shape[1]:  # every robot the delivery is addressed to receives it
            cells = torch.cat([cells, self._addressed(delivered)[r]], -1)
        cells = torch.where(cells >= 0, cells, here[..., None]).flatten(1)  # [n, L*m] (own cell as padding)
        n, N2 = pos.shape[0], self.cfg.N**2
        robot = torch.arange(self.L, device=self.device).repeat_interleave(cells.shape[1] // self.L)
        flat = (robot * N2)[None] + cells  # cell ids into each robot's [L * N2] maps
        belief, aoi = self.belief[r].view(n, self.L * N2), self.aoi[r].view(n, self.L * N2)  # n may be 0
        belief.scatter_(1, flat, self.map[r].gather(1, cells))
        aoi.scatter_(1, flat, torch.zeros_like(flat, dtype=torch.uint8))
        if rows is not None:
            self.belief[rows], self.aoi[rows] = belief.view(n, self.L, N2), aoi.view(n, self.L, N2)

    def _addressed(self, cells: torch.Tensor) -> torch.Tensor:
        """[B, L, m]: the delivered `cells` [B, m] (-1: none) each robot receives: all of them (a
        broadcast), or with env.delivery="scheduled" the robot out on the mission nearest their
        centre only (the first such robot on a tie)."""
        to = cells[:, None].expand(-1, self.L, -1)
        if self.cfg.delivery == "broadcast":
            return to
        got = cells >= 0
        xy = torch.stack([cells % self.cfg.N, cells // self.cfg.N], -1).float()  # [B, m, 2]
        centre = (xy * got[..., None]).sum(1) / got.sum(1, keepdim=True).clamp(min=1)  # [B, 2]
        far = (self.pos.float() - centre[:, None]).square().sum(-1).masked_fill(self.docked, float("inf"))
        receiver = far.argmin(-1)  # [B]
        mine = receiver[:, None] == torch.arange(self.L, device=self.device)  # [B, L]
        return torch.where(mine[..., None], to, -1)

    def _starts(self, n: int) -> torch.Tensor:
        """Start columns [n, L], distinct per grid (one robot: the single-robot env's draw)."""
        N = self.cfg.N
        if self.L == 1:
            return torch.randint(N, (n, 1), generator=self.rng, device=self.device)
        return torch.rand(n, N, generator=self.rng, device=self.device).argsort(-1)[:, :self.L]

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        B, N, dev = self.B, self.cfg.N, self.device
        mask = None if tensordict is None else tensordict.get("_reset", None)
        mask = torch.ones(B, dtype=torch.bool, device=dev) if mask is None else mask.reshape(B).to(dev)
        rows = mask.nonzero().squeeze(-1)
        n = rows.numel()
        start_x = self._starts(n)
        vessel_x = torch.randint(N, (n,), generator=self.rng, device=dev)
        self.pos = self.pos.index_put((rows,), torch.stack([start_x, torch.zeros_like(start_x)], -1))
        self.vessel = self.vessel.index_put((rows,), torch.stack([vessel_x, torch.full_like(vessel_x, N - 1)], -1))
        self.scenario.reset(rows, self.pos[:, 0], self.rng)
        keep = ~mask
        # a target drawn on a start cell is that robot's
        self.ep_targets = self.ep_targets * keep[:, None] + self.scenario.visit(self.pos, mask[:, None].expand(B, self.L))
        self.k, self.ep_tx, self.ep_coll, self.ep_deliv = (t * keep for t in (self.k, self.ep_tx, self.ep_coll, self.ep_deliv))
        self.ep_return = self.ep_return * keep
        self.terminated, self.truncated = self.terminated & keep, self.truncated & keep
        self.window_collided = self.window_collided & keep[:, None]
        self.docked, self.docked_at = self.docked & keep[:, None], self.docked_at * keep[:, None]
        self.send_counts = {k: v * keep[:, None] for k, v in self.send_counts.items()}
        if self.link is not None:
            self.link.reset(rows, self.link_rng)
            self.ep_lost, self.ep_delayed = self.ep_lost * keep, self.ep_delayed * keep
        self.map = self.map.index_copy(0, rows, self.scenario.true_map(self.grid.cell_id(self.pos))[rows])
        self.belief[rows], self.aoi[rows] = UNKNOWN, self.cfg.aoi_max
        self._sense(None if self.channel.whole_map else self.pos.new_empty(B, 0), rows=rows)
        if self.record_heatmaps:
            self.heat_visits += torch.bincount(self.grid.cell_id(self.pos[mask]).flatten(), minlength=N * N)
        return self._observe()

    def _blocked_by_robots(self, attempted: torch.Tensor, can_move: torch.Tensor) -> torch.Tensor:
        """[B, L] moves that fail on another robot: into a cell one holds at slot k, or into the cell
        another robot that can move also enters; the vessel's cell is free to all."""
        if self.L == 1:
            return torch.zeros_like(can_move)
        to, now = self.grid.cell_id(attempted), self.grid.cell_id(self.pos)
        held = ((to[:, :, None] == now[:, None, :]) & self._others).any(-1)
        both = can_move[:, :, None] & can_move[:, None, :] & self._others
        contested = ((to[:, :, None] == to[:, None, :]) & both).any(-1)
        onto_vessel = same_cell(attempted, self.vessel[:, None])
        return (held | contested) & ~onto_vessel

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        action = self.checked_action(("robot", "action"), tensordict.get(("robot", "action"), None))
        sensor_action = self.checked_action(("sensors", "action"), tensordict.get(("sensors", "action"), None))
        cfg, grid, B, L = self.cfg, self.grid, self.B, self.L
        live = ~self.done
        out = live[:, None] & ~self.docked  # [B, L]: the robots still out on the mission
        comm = live & (self.k % cfg.K_p == 0)
        sent_from = self.pos
        action, send_bit = (action, None) if self.senders is None else self.senders.split(action)

        # 1. The moves, against the map of slot k.
        attempted = self.pos + grid.moves[action]
        inside = grid.inside(attempted)
        entering = self.map.gather(1, grid.cell_id(attempted.clamp(0, cfg.N - 1)))
        entering = torch.where(inside, entering, torch.zeros_like(entering))  # UNKNOWN off the map
        chi = self.scenario.progress(self.pos, attempted, action, self.vessel, entering)
        can_move = out & inside & (entering != OBSTACLE)
        moved = can_move & ~self._blocked_by_robots(attempted, can_move)
        if cfg.chi_move == "executed":
            chi = chi & moved
        chi_net = chi.float()
        if cfg.retreat_penalty:  # χ of the reverse move from the new cell, in the same slot-k state
            here = self.map.gather(1, grid.cell_id(self.pos))
            back = self.scenario.progress(attempted, self.pos, action ^ 1, self.vessel, here)
            chi_net = chi_net - (moved & back).float()
        self.pos = torch.where(moved[..., None], attempted, self.pos)
        self.ep_targets = self.ep_targets + self.scenario.visit(self.pos, out)
        docking = out & self.scenario.complete()[:, None] & same_cell(self.pos, self.vessel[:, None])
        self.docked = self.docked | docking
        self.docked_at = torch.where(docking, self.k[:, None] + 1, self.docked_at)
        success = live & self.docked.all(-1)
        sigma = cfg.sigma
        if cfg.sigma_schedule == "progress":
            sigma = cfg.sigma * (1 + self.scenario.stage(self.pos).view(B, -1))
        reward = torch.where(success[:, None], cfg.rho, torch.where(out, sigma * chi_net, 0.0)).float()  # [B, L]

        # 2. The map of slot k+1.
        self.k = self.k + live.long()
        drift = live & ~success & (self.k % cfg.K_p == 0)
        self.scenario.drift(drift, self.rng)
        self.ep_targets = self.ep_targets + self.scenario.visit(self.pos, drift[:, None] & ~self.docked)  # drifts onto a robot
        self.map = self.scenario.true_map(grid.cell_id(self.pos))

        # 3. The channel (with the robots' own messages), then each robot's own sensing; the grids
        # already done keep their maps.
        d = self.channel.deliver(sensor_action, comm)
        task_reward = reward
        if self.senders is not None:
            can_send = out & comm[:, None]
            robots = self.senders.sending(send_bit, can_send)
            views = self.senders.views(self.pos)  # [B, L, F]: what each robot senses at the new slot
            news = self.senders.news(self.belief, self.map, views, self._others) & can_send
            d, robot_collided, robot_delivered = self.senders.merge(d, sensor_action, comm, robots, views)
            for k, v in zip(RobotSenders.COUNTERS, (can_send, news, robots, robots & news, robot_delivered)):
                self.send_counts[k] = self.send_counts[k] + v
            self.ep_deliv = self.ep_deliv + robot_delivered.any(-1)  # close_slot counts the buoys' blocks
            if send_bit is not None:  # a learned sender pays for its collisions, as a buoy does
                reward = reward - cfg.eta * robot_collided.float()
        frozen = (~live).nonzero().squeeze(-1)  # rare under a collector: done grids reset at once
        kept = self.belief[frozen], self.aoi[frozen]  # copies of those grids' maps only
        torch.clamp(self.aoi, max=cfg.aoi_max - 1, out=self.aoi).add_(1)
        cells, got_through = d.cells, d.block  # the blocks the heatmap counts: all delivered, less the lost
        if self.link is not None:  # loss and delay (channels/link.py), the same for the whole team
            cells, values, age, lost, sent = self.link.transmit(d.cells, comm, self.map, self.link_rng)
            if values is not None:
                # at every robot it is addressed to; each robot's FOV is sensed after this
                receive_late(self.belief, self.aoi, self._addressed(cells), values[:, None], age,
                             grid.cell_id(self.pos)[..., None])
                cells = cells[:, :0]
            self.ep_lost = self.ep_lost + lost.long()
            self.ep_delayed = self.ep_delayed + ((sent & ~lost).long() if cfg.link.delay else 0)
            got_through = torch.where(lost, -1, d.block)
        self._sense(cells)
        self.belief[frozen], self.aoi[frozen] = kept

        # 4. Sensor reward shares and episode counters.
        sensor_reward = close_slot(self, d, comm, live, task_reward.sum(-1), success)
        if self.record_heatmaps:
            self.heat_visits += torch.bincount(grid.cell_id(self.pos[out]), minlength=cfg.N**2)
            hit = (got_through >= 0)[:, None] & out  # [B, L]
            C = cfg.C
            if hit.any():
                block = got_through[:, None].expand(B, L)[hit]
                self.heat_blocks += torch.bincount(got_through[got_through >= 0], minlength=C)
                robot_block = grid.block_of_cell[grid.cell_id(sent_from[hit])]
                self.heat_by_robot_block += torch.bincount(robot_block * C + block, minlength=C * C).view(C, C)
        return self._observe(reward[..., None], sensor_reward[..., None])

    def checked_action(self, key: tuple[str, str], action: torch.Tensor | None) -> torch.Tensor:
        """`action` of `key` ("robot" [B, L] or "sensors" [B, G]) as a long tensor, or a ValueError
        naming the key, before the step changes anything."""
        shape, n = ((self.B, self.L), self.cfg.robot_actions) if key[0] == "robot" else ((self.B, self.G), self.cfg.sensor_actions)
        return check_action(key, action, shape, n)

    # ------------------------------------------------------------------ outputs
    def _observe(self, robot_reward=None, sensor_reward=None) -> TensorDict:
        B, L, G, N, dev = self.B, self.L, self.G, self.cfg.N, self.device
        N2 = N * N
        cells = self.grid.cell_id(self.pos)  # [B, L]
        vessel_value = 1 + self.scenario.remaining().to(torch.uint8) if self.cfg.targets_left_in_obs else 1
        vessel = torch.zeros(B, N2, dtype=torch.uint8, device=dev)
        vessel[torch.arange(B, device=dev), self.grid.cell_id(self.vessel)] = vessel_value
        # Positions as each robot sees them: itself 1, teammates 2 (a teammate on its own cell: 1).
        ids = torch.arange(L, device=dev)
        mates = torch.zeros(B, N2, dtype=torch.uint8, device=dev).scatter_(1, cells, 2)
        own = torch.zeros(B, L, N2, dtype=torch.uint8, device=dev).scatter_(2, cells[..., None], 1)
        positions = torch.where(own.bool(), own, mates[:, None].expand(B, L, N2))
        robot_obs = torch.stack([self.belief, self.aoi, positions, vessel[:, None].expand(B, L, N2)], 2)
        # The team's freshest information per cell, and robot l's cell holding l + 1.
        # The first robot with the smallest AoI, per cell, as one min over AoI·L + l: ATen's argmin
        # over the short robot axis of a uint8 tensor is ~40× slower than this (1000 grids: 40 ms).
        key = (self.aoi.to(torch.int16) * L + ids.to(torch.int16)[:, None]).amin(1)  # [B, N2]
        freshest = (key % L).long()[:, None]  # [B, 1, N2]
        team_belief, team_aoi = self.belief.gather(1, freshest)[:, 0], self.aoi.amin(1)
        labelled = torch.zeros(B, N2, dtype=torch.uint8, device=dev).scatter_reduce(
            1, cells, (ids + 1).to(torch.uint8).expand(B, L), reduce="amax")
        shared = torch.stack([team_belief, team_aoi, labelled, vessel], 1)  # [B, 4, N2]
        sensors = torch.cat([shared[:, None].expand(B, G, 4, N2), self.channel.views(self.map)[:, :, None]], 2)
        robot = {"observation": robot_obs.view(B, L, 4, N, N), "docked": self.docked[..., None]}
        sensor = {"observation": sensors.view(B, G, 5, N, N),
                  "comm_slot": (self.k % self.cfg.K_p == 0).view(B, 1, 1).expand(B, G, 1)}
        if robot_reward is not None:
            robot["reward"], sensor["reward"] = robot_reward, sensor_reward
        n_step = self.k.unsqueeze(1)
        robot_n_step = torch.where(self.docked, self.docked_at, self.k[:, None])
        episode = {"n_step": n_step, "success": self.terminated.unsqueeze(1), "return": self.ep_return.unsqueeze(1),
                   "transmissions": self.ep_tx.unsqueeze(1), "collisions": self.ep_coll.unsqueeze(1),
                   "deliveries": self.ep_deliv.unsqueeze(1), "robot_n_step": robot_n_step,
                   "robot_docked": self.docked.clone(), "robot_targets": self.ep_targets.clone()}
        episode.update({k: v.clone() for k, v in self.send_counts.items()})
        if self.link is not None:
            episode["lost"], episode["delayed"] = self.ep_lost.unsqueeze(1), self.ep_delayed.unsqueeze(1)
        bB = self.batch_size
        return TensorDict({
            "robot": TensorDict(robot, [B, L], device=dev),
            "sensors": TensorDict(sensor, [B, G], device=dev),
            "episode": TensorDict(episode, bB, device=dev),
            "slot": n_step.clone(), "done": self.done.unsqueeze(1),
            "terminated": self.terminated.unsqueeze(1), "truncated": self.truncated.unsqueeze(1),
        }, bB, device=dev)
