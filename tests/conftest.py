import os
import sys

import torch

sys.path.insert(0, os.path.dirname(__file__))  # tests/_helpers.py

torch.set_num_threads(1)  # tiny tensors: threads only add overhead on a 2-core runner

import pytest  # noqa: E402


@pytest.fixture(params=["fused", "torch"])
def step_backend(request, monkeypatch):
    """Runs a test once on each step backend: the reference tests written from the model
    (`pytestmark = pytest.mark.usefixtures("step_backend")`) check the C++ step and the tensor step
    alike, rather than the tensor step only through its bit-identity with the C++ one."""
    import _helpers

    monkeypatch.setattr(_helpers, "DEFAULT_BACKEND", request.param)
    return request.param


# --------------------------------------------------------------------------- training pipeline


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory):
    """`smoke_run(experiment, *overrides)` → (run_dir, results) of an in-process smoke run, made
    once per session and shared: tests must not modify the returned directory."""
    cache: dict = {}

    def get(experiment: str, *overrides: str):
        key = (experiment, overrides)
        if key not in cache:
            from _pipeline import smoke_cfg

            from cppomdp_rl.training.run import run_experiment

            run_dir = tmp_path_factory.mktemp(f"smoke_{experiment}")
            cache[key] = (run_dir, run_experiment(smoke_cfg(experiment, *overrides), run_dir))
        return cache[key]

    return get
