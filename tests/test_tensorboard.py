"""TensorBoard as a user meets it: `tensorboard --logdir <run>/tensorboard` serves the phase scalars."""

from __future__ import annotations

import json
import math
import socket
import subprocess
import time
import urllib.error
import urllib.parse
import urllib.request
from pathlib import Path

import imageio.v3 as iio
import pytest

from _pipeline import PYTHON, cli_env

pytestmark = pytest.mark.e2e

TENSORBOARD = Path(PYTHON).parent / "tensorboard"
TAGS = ("r1_robot/loss", "r1_robot/epsilon", "r1_robot/n_step_mean", "r1_robot/success_rate",
        "r1_sensors/loss", "r1_sensors/n_step_mean", "r1_sensors/collisions_per_comm_slot", "r2_robot/loss",
        "r2_robot/n_step_mean", "train/n_step_mean", "eval/n_step_mean", "eval/success_rate",
        "eval_oracle_planner/n_step_mean")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def get_json(url: str):
    with urllib.request.urlopen(url, timeout=10) as r:
        return json.loads(r.read().decode())


def test_tensorboard_serves_the_phase_scalars(smoke_run, tmp_path):
    run_dir, result = smoke_run("djcc_muling")
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    log = open(tmp_path / "tensorboard.log", "w")
    server = subprocess.Popen([str(TENSORBOARD), "--logdir", str(run_dir / "tensorboard"), "--host", "127.0.0.1",
                               "--port", str(port), "--reload_interval", "1"], env=cli_env(), stdout=log,
                              stderr=subprocess.STDOUT)
    try:
        deadline, tags, last_error = time.monotonic() + 90, {}, None
        while time.monotonic() < deadline:
            assert server.poll() is None, (tmp_path / "tensorboard.log").read_text()[-2000:]
            try:
                tags = get_json(f"{base}/data/plugin/scalars/tags")
                if any("eval/n_step_mean" in t for t in tags.values()):
                    break  # the event files have been read
            except (urllib.error.URLError, ConnectionError, OSError) as e:
                last_error = e
            time.sleep(0.5)
        else:
            raise AssertionError(f"TensorBoard not ready after 90 s: {last_error!r}, tags={tags}")

        run = next(r for r, t in tags.items() if "eval/n_step_mean" in t)
        missing = [t for t in TAGS if t not in tags[run]]
        assert not missing, f"missing scalar tags {missing}; run {run!r} has {sorted(tags[run])}"
        values = {}
        for tag in TAGS:
            q = urllib.parse.urlencode({"tag": tag, "run": run})
            points = get_json(f"{base}/data/plugin/scalars/scalars?{q}")  # [[wall_time, step, value], ...]
            assert points, tag
            assert all(len(p) == 3 and math.isfinite(p[2]) for p in points), tag
            values[tag] = points
        # The dashboard shows what results.json says.
        assert values["eval/n_step_mean"][-1][2] == result["evaluation"]["n_step_mean"]
        assert values["eval_oracle_planner/n_step_mean"][-1][2] == result["oracle_planner"]["n_step_mean"]
        # Training curves run along the collected frames, phase after phase.
        steps = [values[f"{t}/n_step_mean"][0][1] for t in ("r1_robot", "r1_sensors", "r2_robot")]
        assert steps == sorted(steps) and steps[0] < steps[-1]
        eps = [p[2] for p in values["r1_robot/epsilon"]]
        assert eps[0] > eps[-1], "epsilon did not anneal over the phase"
        # One rendered test episode, served by the images dashboard as an animated GIF.
        images = get_json(f"{base}/data/plugin/images/tags")
        assert "eval/episode" in images.get(run, {}), f"no video; images of {run!r}: {images.get(run)}"
        q = urllib.parse.urlencode({"tag": "eval/episode", "run": run, "sample": 0})
        (entry,) = get_json(f"{base}/data/plugin/images/images?{q}")
        with urllib.request.urlopen(f"{base}/data/plugin/images/individualImage?{entry['query']}", timeout=10) as r:
            gif = r.read()
        frames = iio.imread(gif, index=None, extension=".gif")
        K = result["config"]["env"]["K"]
        assert gif[:6] == b"GIF89a" and 2 <= len(frames) <= K + 1 and frames.shape[-1] == 3
    finally:
        server.terminate()
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()
        log.close()
