"""Heuristic senders, by the names used in configs."""

from __future__ import annotations

from ..envs.config import EnvConfig
from .base import BlockChooser, Sender
from .centralized import ClosestBlock, MaxAgeFirst, RandomBlock, RoundRobin
from .distributed import Aloha, Silent

SENDERS: dict[str, type[Sender]] = {
    "random": RandomBlock,
    "closest": ClosestBlock,
    "round_robin": RoundRobin,
    "max_age": MaxAgeFirst,
    "aloha": Aloha,
    "silent": Silent,
}


def make_sender(name: str, cfg: EnvConfig, seed: int = 0, **kwargs) -> Sender:
    if name not in SENDERS:
        raise ValueError(f"sender={name!r} is unknown: choose one of {sorted(SENDERS)}")
    return SENDERS[name](cfg, seed=seed, **kwargs)


__all__ = ["SENDERS", "make_sender", "Sender", "BlockChooser", "RandomBlock", "ClosestBlock",
           "RoundRobin", "MaxAgeFirst", "Aloha", "Silent"]
