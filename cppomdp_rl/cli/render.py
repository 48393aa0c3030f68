"""Render episodes of a run or a planner as GIF or MP4.

    python -m cppomdp_rl.cli.render run_dir=experiments/results/reproduce/cjcc_debris_s0 episodes=2 out=episode.gif
    python -m cppomdp_rl.cli.render robot=oracle sender=closest env.task=muling seed=3 out=muling.mp4
    python -m cppomdp_rl.cli.render robot=random sender=aloha env.channel=distributed out=aloha.gif

With run_dir, the run's saved policies (checkpoints/policy.pt) act greedily with the sender of its
last phase, on the run's own env config (`robot=oracle|belief|random` swaps the robot, as in
`cppomdp_rl.cli.evaluate`); without it, `robot` (default oracle) plays with the heuristic `sender` on
`env.*`. One grid plays `skip` + `episodes` episodes one after another from `seed`, exactly as
`python -m cppomdp_rl.cli.evaluate ... n_test=<skip + episodes> num_envs=1 seed=<seed>` plays them, and
the last `episodes` are written, each to its own file: out=episode.gif gives episode_0.gif,
episode_1.gif, ... (episode_<skip>.gif first with skip).

The frames: cppomdp_rl/viz/render.py.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import hydra
from hydra.core.config_store import ConfigStore

from ..config import CONF_DIR
from ..planners import ROBOTS, RandomRobot
from ..viz.render import FORMATS, Episode, Renderer, episode_paths, record, write
from .common import PlayConfig, check_output, check_play, players, run_cli


@dataclass
class RenderConfig(PlayConfig):
    episodes: int = 1
    skip: int = 0  # episodes played (not written) before the first one written, which is episode_<skip>
    out: str = "episode.gif"  # .gif or .mp4; episode i goes to <stem>_<i><suffix>, outside any run folder
    fps: float = 4.0
    dpi: int = 80


ConfigStore.instance().store(name="render_schema", node=RenderConfig)


def check(rc: RenderConfig) -> None:

    if not isinstance(rc.episodes, int) or rc.episodes < 1:
        raise ValueError(f"episodes={rc.episodes!r} is invalid: must be an integer >= 1")
    if not isinstance(rc.skip, int) or rc.skip < 0:
        raise ValueError(f"skip={rc.skip!r} is invalid: must be an integer >= 0")
    if Path(rc.out).suffix not in FORMATS:
        raise ValueError(f"out={rc.out!r} is invalid: must end in one of {FORMATS}")
    if not (isinstance(rc.fps, (int, float)) and 0 < rc.fps <= 60):
        raise ValueError(f"fps={rc.fps!r} is invalid: must be in (0, 60]")
    if not isinstance(rc.dpi, int) or not 16 <= rc.dpi <= 400:
        raise ValueError(f"dpi={rc.dpi!r} is invalid: must be an integer in [16, 400]")
    check_play(rc, ROBOTS)
    check_output("out", episode_paths(rc.out, rc.skip, rc.episodes), rc.overwrite)


def run(rc: RenderConfig) -> list[tuple[Path, Episode]]:
    check(rc)
    env_cfg, sender, learned, name, _, _ = players(rc)
    robot = learned if name == "learned" else RandomRobot(seed=rc.seed) if name == "random" else name
    episodes = record(env_cfg, robot, sender, rc.skip + rc.episodes, rc.seed, rc.device, rc.env_backend)
    renderer, written = Renderer(env_cfg, rc.dpi), []
    try:
        for path, ep in zip(episode_paths(rc.out, rc.skip, rc.episodes), episodes[rc.skip:]):
            write(path, renderer.frames(ep), rc.fps)
            print(f"{path}: N_step {ep.n_step} ({'success' if ep.success else 'not finished'}), "
                  f"{ep.n_step + 1} frames, {ep.collisions} collision slots")
            written.append((path, ep))
    finally:
        renderer.close()
    return written


@hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="render")
def main(cfg) -> None:
    run_cli(run, cfg, "rendering stopped by a signal")  # the files already written stay, complete


if __name__ == "__main__":
    from .common import hydra_entry

    hydra_entry(main)
