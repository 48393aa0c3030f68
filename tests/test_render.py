"""`python -m cppomdp_rl.cli.render`: decoded frames show the episode that an independent evaluation
plays, the cells in their colours, the collisions marked; the run's TensorBoard video."""

from __future__ import annotations

import glob

import imageio.v3 as iio
import numpy as np
import pytest
from _helpers import TASKS
from _pipeline import cli
from tensordict.nn import TensorDictSequential

from cppomdp_rl.envs import CPPOMDPEnv, EnvConfig
from cppomdp_rl.envs.grid import OBSTACLE, TARGET
from cppomdp_rl.planners import OraclePlanner
from cppomdp_rl.cli.render import RenderConfig, run
from cppomdp_rl.viz.render import COLOURS, PANELS, cell_pixel
from cppomdp_rl.senders import make_sender
from cppomdp_rl.training.evaluation import evaluate

TOL = 12  # GIF palettes and anti-aliasing move a colour by a few levels at most


def rgb(name: str) -> np.ndarray:
    return np.round(np.asarray(COLOURS[name]) * 255)


def colour_at(frame: np.ndarray, panel: str, x: float, y: float, n: int) -> np.ndarray:
    return frame[cell_pixel(panel, x, y, n, frame.shape[1], frame.shape[0])].astype(float)


def is_colour(frame, panel, x, y, n, name) -> bool:
    return bool(np.abs(colour_at(frame, panel, x, y, n) - rgb(name)).max() <= TOL)


def render(tmp_path, env: EnvConfig, robot: str, sender: str, seed: int, episodes: int = 1, out: str = "ep.gif"):
    rc = RenderConfig(robot=robot, sender=sender, episodes=episodes, seed=seed, out=str(tmp_path / out),
                      env_backend="torch", env=env)
    return [(path, iio.imread(path, index=None)) for path, _ in run(rc)]


def test_frame_count_is_n_step_plus_one_of_an_independent_evaluation(tmp_path):
    env = EnvConfig(task="debris")
    files = render(tmp_path, env, "oracle", "closest", seed=5, episodes=3)
    ref = evaluate(env.validate(), "oracle", make_sender("closest", env.validate(), seed=5), 3, 1, 5, backend="torch")
    assert [p.name for p, _ in files] == ["ep_0.gif", "ep_1.gif", "ep_2.gif"]
    assert [len(frames) for _, frames in files] == [n + 1 for n in ref["n_step_all"]]
    assert len({n for n in ref["n_step_all"]}) > 1, "pick a seed whose episodes differ in length"


def test_mp4_and_skip(tmp_path):
    env = EnvConfig(task="muling")
    ref = evaluate(env.validate(), "oracle", make_sender("closest", env.validate(), seed=2), 2, 1, 2, backend="torch")
    rc = RenderConfig(robot="oracle", sender="closest", episodes=1, skip=1, seed=2, out=str(tmp_path / "m.mp4"),
                      env_backend="torch", env=env)
    (path, ep), = run(rc)
    assert path.name == "m_1.mp4" and not (tmp_path / "m_0.mp4").exists()
    assert ep.n_step == ref["n_step_all"][1]
    assert len(iio.imread(path, index=None, plugin="FFMPEG")) == ep.n_step + 1


@pytest.mark.parametrize("task", TASKS)
def test_known_cells_have_their_colours_in_the_true_map(tmp_path, task):
    cfg = EnvConfig(task=task)
    (_, frames), = render(tmp_path, cfg, "oracle", "closest", seed=3)
    env = CPPOMDPEnv(cfg, num_envs=1, seed=3, backend="torch")  # the same first reset as the render's
    env.reset()
    N = cfg.N
    true_map = env.map[0].view(N, N)
    robot, vessel = tuple(env.pos[0].tolist()), tuple(env.vessel[0].tolist())
    first = frames[0]
    assert is_colour(first, "true", *vessel, N, "vessel")
    assert is_colour(first, "belief", *vessel, N, "vessel")
    assert is_colour(first, "true", *robot, N, "robot")
    code = OBSTACLE if task == "debris" else TARGET
    cells = [(x, y) for y, x in (true_map == code).nonzero().tolist() if (x, y) not in (robot, vessel)]
    assert cells, f"no {task} object on the map"
    for x, y in cells:
        assert is_colour(first, "true", x, y, N, "wall" if task == "debris" else "target"), (x, y)
    free = [(x, y) for y, x in (true_map == 1).nonzero().tolist() if (x, y) not in (robot, vessel)]
    assert all(is_colour(first, "true", x, y, N, "free") for x, y in free)
    # The belief: a cell seen at slot 0 (the robot's neighbour) in its own colour, far cells unknown.
    x, y = robot
    assert is_colour(first, "belief", x, y + 1, N, "free" if int(true_map[y + 1, x]) == 1 else
                     "wall" if task == "debris" else "target")
    far = colour_at(first, "belief", x, N - 2, N)
    assert any(np.abs(far - rgb(u)).max() <= TOL for u in ("unknown", "unknown_alt")), far


def collision_episode(cfg: EnvConfig, seed: int):
    """(first slot with a collision, buoys that collided there) of the first episode of `seed`, by
    stepping the env with the oracle planner and ALOHA; None if that episode has none."""
    env = CPPOMDPEnv(cfg, num_envs=1, seed=seed, backend="torch")
    policy = TensorDictSequential(OraclePlanner(env), make_sender("aloha", cfg, seed=seed))
    td = env.reset()
    while True:
        k = int(td.get("slot")[0, 0])
        policy(td)
        talking = (td.get(("sensors", "action"))[0] == 1).nonzero().flatten().tolist()
        nxt = env.step(td).get("next")
        if int(nxt.get(("episode", "collisions"))[0, 0]) > int(td.get(("episode", "collisions"))[0, 0]):
            return k, talking
        if bool(nxt.get("done")[0, 0]):
            return None
        td = nxt


def test_a_collision_slot_is_marked(tmp_path):
    cfg = EnvConfig(task="muling", channel="distributed").validate()
    seed, found = next((s, c) for s in range(50) if (c := collision_episode(cfg, s)) is not None)
    k, buoys = found
    assert len(buoys) >= 2
    (_, frames), = render(tmp_path, cfg, "oracle", "aloha", seed=seed)
    bps = cfg.blocks_per_side

    def red_buoys(frame):  # a collided buoy's cell is red (its lower edge, away from the white cross)
        return [g for g in range(cfg.C) if is_colour(frame, "channel", g % bps, g // bps - 0.38, bps, "collision")]

    def red_pixels(frame):
        return int((np.abs(frame.astype(float) - rgb("collision")).max(-1) <= TOL).sum())

    # Frame k + 1 shows the outcome of communication slot k: the buoys that transmitted, red.
    assert red_buoys(frames[k + 1]) == sorted(buoys)
    assert red_pixels(frames[k + 1]) > 200
    assert red_buoys(frames[0]) == [] and red_pixels(frames[0]) == 0  # nothing sent yet
    if k >= cfg.K_p:  # the window before: no collision (k is the first one)
        assert red_pixels(frames[k]) == 0
    # The collided blocks are outlined (dashed, red) on the true map.
    left, bottom, w, h = PANELS["true"]
    H, W = frames.shape[1:3]
    panel = frames[:, int((1 - bottom - h) * H):int((1 - bottom) * H), int(left * W):int((left + w) * W)]
    assert red_pixels(panel[k + 1]) > 50 and red_pixels(panel[0]) == 0


@pytest.mark.e2e
def test_errors_name_the_key(tmp_path):
    for args, key in ((["out=ep.png"], "out="), (["episodes=0"], "episodes="), (["robot=nobody"], "robot="),
                      (["skip=-1"], "skip="), (["sender=nobody"], "sender=")):
        p = cli(*args, cwd=tmp_path, module="cppomdp_rl.cli.render")
        assert p.returncode == 2, (args, p.stderr[-2000:])
        assert p.stderr.startswith("error: ") and key in p.stderr and "Traceback" not in p.stderr, p.stderr
    assert list(tmp_path.iterdir()) == []


def video_frames(run_dir):
    from tensorboard.backend.event_processing.event_accumulator import IMAGES, EventAccumulator

    (events,) = glob.glob(str(run_dir / "tensorboard" / "events.out.tfevents.*"))
    ea = EventAccumulator(events, size_guidance={IMAGES: 0})
    ea.Reload()
    if "eval/episode" not in ea.Tags()["images"]:
        return None
    (image,) = ea.Images("eval/episode")
    return iio.imread(image.encoded_image_string, index=None, extension=".gif")


@pytest.mark.e2e
def test_the_run_logs_one_test_episode_as_a_tensorboard_video(smoke_run):
    from cppomdp_rl.training.load import load_run

    run_dir, result = smoke_run("oc_debris")
    frames = video_frames(run_dir)
    assert frames is not None, "no eval/episode video in the run's events"
    # The same episode, played again from the saved policy: its N_step + 1 frames.
    cfg, robot, sender_for = load_run(run_dir)
    seed = (cfg.seed + 1_000_003) % (2**31)
    ref = evaluate(cfg.env, robot, sender_for(seed), 1, 1, seed, backend="torch")
    assert len(frames) == ref["n_step_all"][0] + 1
    assert frames.shape[1:] == (144, 384, 3)


@pytest.mark.e2e
def test_no_video_without_figures(smoke_run):
    run_dir, _ = smoke_run("oc_debris", "figures=false")
    assert (run_dir / "tensorboard").is_dir() and video_frames(run_dir) is None
    assert not (run_dir / "figures").exists()


@pytest.mark.results
def test_the_readme_gifs_are_committed_small_and_decode():
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    readme = (root / "README.md").read_text()
    gifs = sorted((root / "docs" / "media").glob("*.gif"))
    assert len(gifs) >= 2
    for gif in gifs:
        assert f"(docs/media/{gif.name})" in readme, gif.name
        assert gif.stat().st_size <= 1_000_000, (gif.name, gif.stat().st_size)
        frames = iio.imread(gif, index=None)
        assert 2 <= len(frames) <= 101 and frames.shape[1:] == (288, 768, 3)


def test_robot_messages_are_recorded_as_the_env_counted_them():
    from cppomdp_rl.viz.render import Renderer, record

    cfg = EnvConfig(task="muling", channel="distributed", n_robots=2, n_targets=4, robots_send="aloha").validate()
    ep = record(cfg, "oracle", make_sender("silent", cfg), 1, 3)[0]
    views = [s for s in ep.slots if s.robot_view >= 0]
    clashes = [s for s in ep.slots if len(s.robots_sent) == 2]
    assert views and clashes  # seed 3: both outcomes within one episode
    s = views[0]
    assert s.robots_sent == (s.robot_view,) and len(s.view_cells) == 5  # v_l = 1: own cell and 4 neighbours
    assert s.robots[s.robot_view] in s.view_cells  # the view around the sender, where it was when it sent
    r = Renderer(cfg, 40)
    try:
        assert r.caption(s) == f"slot {s.sent_at}: robot {s.robot_view}'s view"
        assert r.caption(clashes[0]) == f"slot {clashes[0].sent_at}: collision (robot 0, robot 1)"
    finally:
        r.close()
