"""The one validated parameter object of the CP-POMDP world.

Every number the paper or SPEC.md fixes lives here with its default; `validate()` raises a
`ValueError` naming the key and the allowed range before anything is built.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

from .channels import CHANNELS
from .channels.link import LinkConfig
from .channels.robot_senders import ROBOT_SENDING
from .checks import finite_in
from .grid import drift_cdf
from .scenarios import SCENARIOS

SIGMA_SCHEDULES = ("constant", "progress")
CHI_MOVES = ("attempted", "executed")  # env.chi_move
# Rewards and penalties are float32 in the env and the DQN targets: bounded far below overflow.
MAX_REWARD = 1e6
MAX_DRIFT_POWER = 100.0
MAX_TARGETS = 8
MAX_ROBOTS = 8
DELIVERIES = ("broadcast", "scheduled")


@dataclass
class EnvConfig:
    task: str = "muling"
    channel: str = "centralized"
    N: int = 12  # grid side; divisible by blocks_per_side
    K: int = 100  # slots per episode
    K_p: int = 5  # communication / map-dynamics period
    blocks_per_side: int = 3  # the partition C has blocks_per_side**2 blocks
    G: int = 9  # buoys in the distributed channel (one per block)
    v_l: float = 1.0  # robot field of view radius (Euclidean); the paper gives no value
    rho: float = 10.0  # final reward (Sec. V-B; Table II says 1.0)
    sigma: float = 0.22  # intermediate reward (Table II)
    sigma_schedule: str = "constant"  # "progress": sigma grows as the mission advances (Sec. V-B)
    # −σ for a move whose reverse would earn σ (χ of the way back), so a back-and-forth pair nets 0.
    # Not in the paper (off = SPEC): its σ pays a robot that steps toward a goal and back forever.
    retreat_penalty: bool = False
    # Which move χ judges: "attempted" (the paper's χ(s, a), so a blocked push toward a debris opening
    # earns σ: docs/model.md) or "executed" (σ only for a move that happened).
    chi_move: str = "attempted"
    eta: float = 1.0  # collision penalty per colliding transmitter
    # The vessel's cell in the observation holds 1 + the targets still to visit instead of 1. Not in
    # the paper (off = SPEC): without it a memoryless robot that sees no target cannot tell "search"
    # (targets left, out of sight) from "go home" (all visited): the observation is the same.
    targets_left_in_obs: bool = False
    n_targets: int = 2  # data muling
    # Robots on the grid (docs/model.md, "Several robots"): 1 is the paper's setting (CPPOMDPEnv);
    # more run in TeamEnv (envs/team_env.py), which shares the scenarios and channels.
    n_robots: int = 1
    # Robots that also send their own view on the collision channel (channels/robot_senders.py):
    # "never" (the paper's robot), "aloha" (each with probability robot_send_p per communication
    # slot) or "learned" (the robot's action carries a send bit: 8 actions). Teams only.
    robots_send: str = "never"
    robot_send_p: float = 0.5
    # Who of a team receives a buoy's block: "broadcast" (every robot, the acoustic channel) or
    # "scheduled" (the one robot out on the mission nearest the block, picked by a central scheduler).
    delivery: str = "broadcast"
    drift_power: float = 2.0  # P(z') ∝ (N - |z' - z|)^drift_power for openings and targets
    aoi_cap: int = 0  # AoI value that stands for "never seen"; 0 means K
    robot_cell_stays_free: bool = True  # a moving wall never closes over the robot's own cell
    link: LinkConfig = field(default_factory=LinkConfig)  # loss and delay under the channel (channels/link.py)

    @property
    def C(self) -> int:
        return self.blocks_per_side**2

    @property
    def block(self) -> int:
        return self.N // self.blocks_per_side

    @property
    def n_sensors(self) -> int:
        return CHANNELS[self.channel].sensors(self)

    @property
    def sensor_actions(self) -> int:
        return CHANNELS[self.channel].actions(self)

    @property
    def robot_actions(self) -> int:
        return 8 if self.robots_send == "learned" else 4  # a move, and with "learned" a send bit

    @property
    def aoi_max(self) -> int:
        return self.aoi_cap or self.K

    @classmethod
    def from_kwargs(cls, **kwargs) -> "EnvConfig":
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(kwargs) - known)
        if unknown:
            raise ValueError(f"unknown env config key(s) {unknown}; known keys: {sorted(known)}")
        if isinstance(kwargs.get("link"), dict):  # link={"model": "erasure", "p": 0.2}
            link_keys = {f.name for f in fields(LinkConfig)}
            unknown = sorted(set(kwargs["link"]) - link_keys)
            if unknown:
                raise ValueError(f"unknown env.link key(s) {unknown}; known keys: {sorted(link_keys)}")
            kwargs["link"] = LinkConfig(**kwargs["link"])
        return cls(**kwargs).validate()

    def validate(self) -> "EnvConfig":
        def need(ok: bool, key: str, allowed: str) -> None:
            if not ok:
                raise ValueError(f"env.{key}={getattr(self, key)!r} is invalid: must be {allowed}")

        need(self.task in SCENARIOS, "task", f"one of {tuple(SCENARIOS)}")
        need(self.channel in CHANNELS, "channel", f"one of {tuple(CHANNELS)}")
        need(self.sigma_schedule in SIGMA_SCHEDULES, "sigma_schedule", f"one of {SIGMA_SCHEDULES}")
        need(self.chi_move in CHI_MOVES, "chi_move", f"one of {CHI_MOVES}")
        need(isinstance(self.blocks_per_side, int) and self.blocks_per_side >= 1, "blocks_per_side", "an integer >= 1")
        need(
            isinstance(self.N, int) and self.N >= 2 * self.blocks_per_side and self.N % self.blocks_per_side == 0,
            "N",
            f"an integer >= {2 * self.blocks_per_side} divisible by blocks_per_side={self.blocks_per_side}",
        )
        for component in (SCENARIOS[self.task], CHANNELS[self.channel]):  # what the task and the channel need
            wrong = component.check(self)
            if wrong:
                need(False, *wrong)
        need(isinstance(self.K, int) and self.K >= 1, "K", "an integer >= 1")
        need(isinstance(self.K_p, int) and 1 <= self.K_p <= self.K, "K_p", f"an integer in [1, K={self.K}]")
        need(finite_in(self.v_l, 0, 2 * self.N), "v_l", f"finite, in [0, 2N={2 * self.N}] (2N sees the whole grid)")
        need(finite_in(self.rho, 0, MAX_REWARD, open_lo=True), "rho", f"finite, in (0, {MAX_REWARD:g}]")
        need(finite_in(self.sigma, 0, MAX_REWARD), "sigma", f"finite, in [0, {MAX_REWARD:g}]")
        need(finite_in(self.eta, 0, MAX_REWARD), "eta", f"finite, in [0, {MAX_REWARD:g}]")
        need(isinstance(self.n_targets, int) and 1 <= self.n_targets <= MAX_TARGETS, "n_targets",
             f"an integer in [1, {MAX_TARGETS}]")
        need(isinstance(self.n_robots, int) and 1 <= self.n_robots <= min(self.N, MAX_ROBOTS), "n_robots",
             f"an integer in [1, {min(self.N, MAX_ROBOTS)}] (the robots start on distinct cells of the bottom row)")
        need(finite_in(self.drift_power, 0, MAX_DRIFT_POWER), "drift_power", f"finite, in [0, {MAX_DRIFT_POWER:g}]")
        drift_cdf(self.N, self.drift_power)  # the dynamics' table itself must be finite (N**drift_power)
        need(isinstance(self.aoi_cap, int) and 0 <= self.aoi_cap <= 255, "aoi_cap", "an integer in [0, 255] (0 means K)")
        need(self.aoi_max <= 255, "K", "<= 255 unless aoi_cap is set (AoI is stored as uint8)")
        need(isinstance(self.link, LinkConfig), "link", "an env.link config (channels/link.py)")
        self.link.validate(not CHANNELS[self.channel].whole_map, self.K)
        need(self.robots_send in ROBOT_SENDING, "robots_send", f"one of {ROBOT_SENDING}")
        if self.robots_send != "never":
            need(self.n_robots > 1, "robots_send", "'never' with one robot (robots send to a team: env.n_robots > 1)")
            need(CHANNELS[self.channel].collides, "robots_send",
                 "'never' on a channel without collisions (robots share the buoys' collision channel: "
                 "env.channel='distributed', as in DJCC and NC)")
        need(finite_in(self.robot_send_p, 0, 1), "robot_send_p", "finite, in [0, 1]")
        need(self.delivery in DELIVERIES, "delivery", f"one of {DELIVERIES}")
        if self.delivery == "scheduled":
            need(self.n_robots > 1, "delivery", "'broadcast' with one robot (a scheduler picks among a team)")
            need(not CHANNELS[self.channel].whole_map, "delivery", "'broadcast' on the oracle channel (no blocks to address)")
            need(self.robots_send == "never", "delivery",
                 "'broadcast' with robots that send (a robot's view reaches the whole team)")
        return self
