"""Episodes as frames, GIF or MP4: what the world was, what the robot believed, what the channel did.

`record` plays episodes on one grid exactly as the evaluation plays them, `Renderer` draws them,
`write` encodes them, `video` gives one episode in TensorBoard's layout (training's end-of-run
video). The command that renders a run or a planner is cppomdp_rl/cli/render.py.
A frame is one slot k = 0 … N_step (N_step + 1 frames: the initial state, then one per slot), in
three panels:

- **true map** M_k: free cells white, walls brown, targets orange, the vessel's cell green, the
  robot a blue disc;
- **belief** M̂_k in the same colours, darkened by its age of information (fresh: full colour,
  then 60 % · sqrt(AoI / cap) darker, so that the first slots of age show); cells never seen are a
  grey checkerboard;
- **channel**: the outcome of the last communication slot (sent at slot j, seen from slot j + 1
  on): the delivered block filled purple (and outlined purple on both maps), naming the sensor
  (CJCC's one sensor, or DJCC's buoy g, which owns block g); on a collision every buoy that
  transmitted is filled red with a cross (dashed red outlines on the maps) and nothing is
  delivered; with robots that send (env.robots_send), a robot's delivered view is outlined on both
  maps in that robot's colour, and the caption names the robots that sent or collided;

with "slot k / N_step" above them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
import torch

from ..envs import CPPOMDPEnv, EnvConfig, TeamEnv, make_env
from ..envs.channels import CHANNELS
from ..envs.grid import FREE, OBSTACLE, TARGET, UNKNOWN

FORMATS = (".gif", ".mp4")

# RGB in [0, 1]; the tests read these colours back from decoded frames.
COLOURS = {
    "free": (1.0, 1.0, 1.0),
    "wall": (0.55, 0.33, 0.16),
    "target": (1.0, 0.6, 0.0),
    "vessel": (0.0, 0.62, 0.3),
    "robot": (0.1, 0.3, 0.9),
    "unknown": (0.7, 0.7, 0.7),
    "unknown_alt": (0.84, 0.84, 0.84),
    "delivered": (0.6, 0.1, 0.8),
    "collision": (0.9, 0.0, 0.0),
}
CODE_COLOUR = {FREE: "free", OBSTACLE: "wall", TARGET: "target", UNKNOWN: "unknown"}
AOI_SHADE = 0.6  # a belief cell at the AoI cap is this much darker than a fresh one (sqrt scale)
SUB = 4  # image pixels per cell side in the map images (the checkerboard of unknown cells)

# Figure layout (fractions of the figure): three square panels side by side, the title above.
FIG_INCHES = (9.6, 3.6)  # at dpi 80: 768 x 288 pixels (multiples of 16, as video codecs want)
PANELS = {"true": (0.02, 0.04, 0.30, 0.80), "belief": (0.35, 0.04, 0.30, 0.80),
          "channel": (0.68, 0.04, 0.30, 0.80)}


# ---------------------------------------------------------------------------- recording
@dataclass
class Slot:
    """What one frame shows: the state at slot k and the last communication slot's outcome."""

    k: int
    true_map: np.ndarray  # [N, N] uint8 cell codes, row 0 at the bottom
    belief: np.ndarray  # [N, N] uint8
    aoi: np.ndarray  # [N, N] uint8
    robots: tuple[tuple[int, int], ...]  # (x, y) of each robot
    vessel: tuple[int, int]
    sent_at: Optional[int] = None  # the last communication slot before k (None: none yet)
    block: int = -1  # the block delivered from it, -1 if none
    transmitters: tuple[int, ...] = ()  # the sensors that transmitted at it
    collided: tuple[int, ...] = ()  # the sensors that transmitted into a collision
    robots_sent: tuple[int, ...] = ()  # with robots that send: the robots that transmitted at it
    robot_view: int = -1  # the robot whose view was delivered, -1 if none
    view_cells: tuple[tuple[int, int], ...] = ()  # (x, y) of that view's cells


@dataclass
class Episode:
    slots: list[Slot]
    n_step: int
    success: bool
    collisions: int
    cfg: EnvConfig


def _snapshot(env: CPPOMDPEnv | TeamEnv, sent: dict) -> Slot:
    """Grid 0's slot. With several robots the belief shown is the team's freshest per cell (what
    the sensors observe), and every robot is drawn in its own colour."""
    N = env.cfg.N
    grid = lambda t: t[0].reshape(N, N).cpu().numpy().copy()  # noqa: E731
    belief, aoi = env.belief, env.aoi
    if belief.dim() == 3:  # [B, robots, N*N]
        freshest = aoi.argmin(1, keepdim=True)
        belief, aoi = belief.gather(1, freshest)[:, 0], aoi.gather(1, freshest)[:, 0]
    robots = tuple(tuple(p) for p in env.pos[0].view(-1, 2).tolist())
    return Slot(int(env.k[0]), grid(env.map), grid(belief), grid(aoi), robots, tuple(env.vessel[0].tolist()), **sent)


def _robot_messages(env: TeamEnv, nxt, sent: dict, before: dict) -> dict:
    """The communication slot's outcome with robots on the channel, from the episode counters it
    moved (`before`: their values at the slot): who of the robots sent, whose view got through, and
    whether anyone collided (the buoys that sent then collided too)."""
    ep = nxt.get("episode")
    grew = lambda key: (ep.get(key)[0] - before[key]).nonzero().flatten().tolist()  # noqa: E731
    robots, through = tuple(grew("robot_transmissions")), grew("robot_deliveries")
    out = {**sent, "robots_sent": robots}
    if len(robots) + len(sent["transmitters"]) >= 2:  # a collision on the shared channel
        return {**out, "block": -1, "collided": sent["transmitters"]}
    if through:
        l = through[0]
        cells = env.senders.views(env.pos)[0, l].unique().tolist()
        return {**out, "robot_view": l, "view_cells": tuple((c % env.cfg.N, c // env.cfg.N) for c in cells)}
    return out


@torch.no_grad()
def record(env_cfg: EnvConfig, robot, sender, episodes: int, seed: int, device: str = "cpu",
           backend: str = "auto") -> list[Episode]:
    """Plays `episodes` episodes on one grid, as `training.evaluation.evaluate(..., num_envs=1)`
    does with the same seed, and records every slot. `robot` is a policy module or a planner name."""
    from tensordict.nn import TensorDictSequential
    from torchrl.envs.utils import ExplorationType, set_exploration_type

    env = make_env(env_cfg, num_envs=1, device=device, seed=seed, backend=backend)
    if isinstance(robot, str):
        from ..planners import PLANNERS

        robot = PLANNERS[robot](env)
    policy = TensorDictSequential(robot, sender)
    cfg, out = env.cfg, []
    td = env.reset()
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        for i in range(episodes):
            if i:
                td.set("_reset", torch.ones(1, 1, dtype=torch.bool, device=env.device))
                td = env.reset(td).exclude("_reset")
            sent = {}  # the last communication slot's outcome
            before = {key: td.get(("episode", key))[0].clone() for key in getattr(env, "send_counts", ())}
            slots = [_snapshot(env, sent)]
            while True:
                k = int(env.k[0])
                policy(td)
                if k % cfg.K_p == 0:  # what the channel makes of the sensors' actions (a pure function)
                    actions = td.get(("sensors", "action"))
                    d = env.channel.deliver(actions, torch.ones(1, dtype=torch.bool, device=env.device))
                    talking = tuple(env.channel.transmitting(actions)[0].nonzero().flatten().tolist())
                    sent = {"sent_at": k, "block": int(d.block[0]), "transmitters": talking,
                            "collided": tuple(d.collided[0].nonzero().flatten().tolist())}
                td = env.step(td).get("next")
                if k % cfg.K_p == 0 and getattr(env, "senders", None) is not None:
                    sent = _robot_messages(env, td, sent, before)
                before = {key: td.get(("episode", key))[0].clone() for key in getattr(env, "send_counts", ())}
                slots.append(_snapshot(env, sent))
                if bool(td.get("done")[0, 0]):
                    ep = td.get("episode")
                    out.append(Episode(slots, int(ep.get("n_step")[0, 0]), bool(ep.get("success")[0, 0]),
                                       int(ep.get("collisions")[0, 0]), cfg))
                    break
    return out


# ---------------------------------------------------------------------------- drawing
TEAM_TAB10 = (0, 3, 6, 9, 7, 8)  # tab10's blue, red, pink, cyan, grey, olive: none a map colour


def robot_colour(i: int, n: int) -> tuple[float, float, float]:
    """The one robot in the robot colour; several in colours of matplotlib's tab10 that no cell uses
    (its orange, green, brown and purple are the target's, the vessel's, a wall's, a delivery's)."""
    if n == 1:
        return COLOURS["robot"]
    import matplotlib

    return tuple(matplotlib.colormaps["tab10"](TEAM_TAB10[i % len(TEAM_TAB10)])[:3])


def _rgb(name: str) -> np.ndarray:
    return np.asarray(COLOURS[name], dtype=float)


def map_image(codes: np.ndarray, vessel: tuple[int, int], aoi: Optional[np.ndarray] = None,
              aoi_max: int = 1) -> np.ndarray:
    """[N*SUB, N*SUB, 3] RGB of a map (row 0 at the bottom, for origin="lower"): the cell codes'
    colours, the vessel's cell green, darkened by AoI where `aoi` is given; unknown: checkerboard."""
    N = codes.shape[0]
    img = np.empty((N, N, 3))
    for code, name in CODE_COLOUR.items():
        img[codes == code] = _rgb(name)
    if aoi is not None:  # known cells only: an unknown cell's AoI is always the cap
        shade = 1 - AOI_SHADE * np.sqrt(np.minimum(aoi, aoi_max) / max(aoi_max, 1))
        img *= np.where(codes == UNKNOWN, 1.0, shade)[..., None]
    img = img.repeat(SUB, 0).repeat(SUB, 1)
    half = np.arange(N * SUB) // (SUB // 2)
    checker = (half[:, None] + half[None]) % 2 == 1
    img[(codes == UNKNOWN).repeat(SUB, 0).repeat(SUB, 1) & checker] = _rgb("unknown_alt")
    # The robot always knows where the vessel is (its observation's fourth channel): green, unshaded.
    img[vessel[1] * SUB:(vessel[1] + 1) * SUB, vessel[0] * SUB:(vessel[0] + 1) * SUB] = _rgb("vessel")
    return img


def cell_pixel(panel: str, x: float, y: float, n: int, width: int, height: int) -> tuple[int, int]:
    """(row, column) in a frame of `width` × `height` pixels of the point (x, y) of a panel in cell
    units (cell centres at integers, row 0 at the bottom): `n` cells a side, N for "true" and
    "belief", blocks_per_side for "channel" (whose cell c is block c)."""
    left, bottom, w, h = PANELS[panel]
    col = (left + (x + 0.5) / n * w) * width
    row = (1 - (bottom + (y + 0.5) / n * h)) * height
    return int(row), int(col)


class Renderer:
    """One matplotlib figure (Agg): the static parts are drawn once, and each frame restores them
    and draws only what changes (blitting); frames come out as RGB arrays."""

    def __init__(self, cfg: EnvConfig, dpi: int = 80):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.patches import Circle, Rectangle

        self.cfg, self.plt = cfg, plt
        N, bps = cfg.N, cfg.blocks_per_side
        self.b = N // bps
        self.fig = fig = plt.figure(figsize=FIG_INCHES, dpi=dpi)
        self.axes = {name: fig.add_axes(rect) for name, rect in PANELS.items()}
        for a in self.axes.values():
            a.set_xticks([])
            a.set_yticks([])
        self.images, self.robots, self.outlines, self.views = {}, {}, {}, {}
        for name in ("true", "belief"):
            ax = self.axes[name]
            self.images[name] = ax.imshow(np.ones((N * SUB, N * SUB, 3)), origin="lower", animated=True,
                                          extent=(-0.5, N - 0.5, -0.5, N - 0.5), interpolation="nearest")
            self.robots[name] = [ax.add_patch(Circle((0, 0), 0.36, color=robot_colour(i, cfg.n_robots), animated=True))
                                 for i in range(cfg.n_robots)]
            self.outlines[name] = [ax.add_patch(Rectangle(
                ((c % bps) * self.b - 0.5, (c // bps) * self.b - 0.5), self.b, self.b, fill=False, lw=2.4,
                animated=True)) for c in range(cfg.C)]
            self.grid_lines = [ax.plot([v - 0.5] * 2, [-0.5, N - 0.5], color="0.55", lw=0.6, animated=True)[0]
                               for v in range(self.b, N, self.b)]
            self.grid_lines += [ax.plot([-0.5, N - 0.5], [v - 0.5] * 2, color="0.55", lw=0.6, animated=True)[0]
                                for v in range(self.b, N, self.b)]
            self.images[name].grid_lines = self.grid_lines  # drawn over the image, under the robot
        self.axes["true"].set_title("true map", fontsize=10)
        self.axes["belief"].set_title("robot's belief (darker: older)" if cfg.n_robots == 1 else
                                      "the team's freshest belief", fontsize=10)
        ax = self.axes["channel"]
        ax.set_xlim(-0.5, bps - 0.5)
        ax.set_ylim(-0.5, bps - 0.5)
        self.cells, self.crosses, self.labels = [], [], []
        for c in range(cfg.C):
            x, y = c % bps, c // bps
            ax.add_patch(Rectangle((x - 0.45, y - 0.45), 0.9, 0.9, facecolor="white", edgecolor="0.5", lw=1))
            ax.text(x, y, str(c), ha="center", va="center", fontsize=9, color="0.3")
            # Drawn only over a block that was delivered or collided.
            self.cells.append(ax.add_patch(Rectangle((x - 0.45, y - 0.45), 0.9, 0.9, edgecolor="0.5", lw=1,
                                                     animated=True)))
            self.crosses.append(ax.plot([x - 0.3, x + 0.3, np.nan, x - 0.3, x + 0.3],
                                        [y - 0.3, y + 0.3, np.nan, y + 0.3, y - 0.3],
                                        color="white", lw=3, animated=True)[0])
            self.labels.append(ax.text(x, y, str(c), ha="center", va="center", fontsize=9, color="white",
                                       animated=True))
        for a in self.axes.values():
            a.set_aspect("equal")
        self.channel_title = ax.text(0.5, 1.03, "", transform=ax.transAxes, ha="center", va="bottom", fontsize=9,
                                     animated=True)
        fig.text(0.49, 0.95, f"{cfg.task} · {cfg.channel} channel", ha="right", va="center", fontsize=11)
        self.title = fig.text(0.51, 0.95, "", ha="left", va="center", fontsize=11, animated=True)
        fig.canvas.draw()  # the static parts, once
        self.background = fig.canvas.copy_from_bbox(fig.bbox)

    def _sensor(self, g: int) -> str:
        return CHANNELS[self.cfg.channel].sensor_label(g)

    def caption(self, s: Slot) -> str:
        if CHANNELS[self.cfg.channel].whole_map:
            return "oracle channel: the whole map every slot"
        if s.sent_at is None:
            return "no communication slot yet"
        robots = [f"robot {r}" for r in s.robots_sent]
        if s.collided or len(robots) >= 2:
            return f"slot {s.sent_at}: collision ({', '.join([self._sensor(g) for g in s.collided] + robots)})"
        if s.robot_view >= 0:
            return f"slot {s.sent_at}: robot {s.robot_view}'s view"
        if s.block >= 0:
            return f"slot {s.sent_at}: block {s.block} from {self._sensor(s.transmitters[0] if s.transmitters else 0)}"
        return f"slot {s.sent_at}: nobody transmitted"

    def frame(self, s: Slot, n_step: int) -> np.ndarray:
        """[H, W, 3] uint8 of one slot."""
        cfg, fig = self.cfg, self.fig
        fig.canvas.restore_region(self.background)
        self.images["true"].set_data(map_image(s.true_map, s.vessel))
        self.images["belief"].set_data(map_image(s.belief, s.vessel, s.aoi, cfg.aoi_max))
        marked = {c: "collision" for c in s.collided}
        if s.block >= 0:
            marked[s.block] = "delivered"
        for name in ("true", "belief"):
            ax = self.axes[name]
            ax.draw_artist(self.images[name])
            for line in self.images[name].grid_lines:
                ax.draw_artist(line)
            for c, kind in marked.items():
                rect = self.outlines[name][c]
                rect.set_edgecolor(COLOURS[kind])
                rect.set_linestyle("--" if kind == "collision" else "-")
                ax.draw_artist(rect)
            for patch, xy in zip(self.robots[name], s.robots):
                patch.center = xy
                ax.draw_artist(patch)
            for patch in self._view_patches(name, s):
                ax.draw_artist(patch)
        ax = self.axes["channel"]
        for c, kind in marked.items():
            self.cells[c].set_facecolor(COLOURS[kind])
            ax.draw_artist(self.cells[c])
            if kind == "collision":
                ax.draw_artist(self.crosses[c])
            ax.draw_artist(self.labels[c])
        self.channel_title.set_text(self.caption(s))
        ax.draw_artist(self.channel_title)
        self.title.set_text(f"slot {s.k} / N_step {n_step}")
        fig.draw_artist(self.title)
        return np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()

    def _view_patches(self, name: str, s: Slot) -> list:
        """The outlines of a robot's delivered view on panel `name`, in that robot's colour (made
        the first time a view that large is drawn: the view's size follows env.v_l)."""
        from matplotlib.patches import Rectangle

        patches = self.views.setdefault(name, [])
        while len(patches) < len(s.view_cells):
            patches.append(self.axes[name].add_patch(Rectangle((0, 0), 1, 1, fill=False, lw=1.6, animated=True)))
        colour = robot_colour(max(s.robot_view, 0), self.cfg.n_robots)
        for patch, (x, y) in zip(patches, s.view_cells):
            patch.set_xy((x - 0.5, y - 0.5))
            patch.set_edgecolor(colour)
        return patches[:len(s.view_cells)]

    def frames(self, episode: Episode) -> np.ndarray:
        """[N_step + 1, H, W, 3] uint8."""
        return np.stack([self.frame(s, episode.n_step) for s in episode.slots])

    def close(self) -> None:
        self.plt.close(self.fig)


def write(path: Path, frames: np.ndarray, fps: float) -> None:
    """GIF through imageio's pillow plugin, MP4 through imageio-ffmpeg (libx264); a file at `path`
    is always complete."""
    import imageio.v3 as iio

    path = Path(path)
    partial = path.with_name(f".{path.stem}.partial{path.suffix}")  # renamed when complete
    try:
        if path.suffix == ".gif":
            iio.imwrite(partial, frames, plugin="pillow", duration=1000 / fps, loop=0)
        else:
            iio.imwrite(partial, frames, plugin="FFMPEG", fps=fps, macro_block_size=16)
        partial.replace(path)
    finally:
        partial.unlink(missing_ok=True)


def episode_paths(out: str, skip: int, episodes: int) -> list[Path]:
    p = Path(out)
    return [p.with_name(f"{p.stem}_{i}{p.suffix}") for i in range(skip, skip + episodes)]


def video(env_cfg: EnvConfig, robot, sender, seed: int, dpi: int = 40, device: str = "cpu",
          backend: str = "auto") -> np.ndarray:
    """One episode as a [1, N_step + 1, 3, H, W] uint8 array (SummaryWriter.add_video's layout);
    dpi 40 gives 384 × 144 frames."""
    ep = record(env_cfg, robot, sender, 1, seed, device, backend)[0]
    r = Renderer(env_cfg, dpi)
    try:
        return r.frames(ep).transpose(0, 3, 1, 2)[None]
    finally:
        r.close()
