"""Does a finished run's recorded config agree with the one a study asks for? (the keys that count:
cppomdp_rl/config/keys.py)."""

from __future__ import annotations

from typing import Optional

from ..config.keys import CONTEXT_SECTIONS, HOW_RUN, flatten
from ..machine import resolve_precision


def differences(recorded: dict, wanted: dict) -> dict:
    """{key: (recorded value, wanted value)} over the keys a recorded config holds and the flattened
    `wanted` config has, where they differ (keys that compute nothing and the study's own section
    left out), sorted."""
    out = {}
    for key, value in sorted(flatten(recorded).items()):
        if key in HOW_RUN or key.split(".", 1)[0] in CONTEXT_SECTIONS or key not in wanted:
            continue
        want = wanted[key]
        if key == "precision":  # a run records `auto` resolved (machine.resolve_precision)
            want = resolve_precision(want, wanted.get("device", "cpu"))
        if value != want:
            out[key] = (value, want)
    return out


def disagreement(recorded: dict, cfg) -> Optional[str]:
    """The first config key on which a finished run's recorded config and `cfg` (a dataclass) differ,
    as 'key=recorded (study: wanted)'; None when they agree on every key the record holds."""
    for key, (value, want) in differences(recorded, flatten(cfg)).items():
        return f"{key}={value!r} (the study: {want!r})"
    return None


__all__ = ["differences", "disagreement"]
