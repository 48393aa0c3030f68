"""Greedy evaluation over N episodes: N_step distribution, success, channel use, heatmaps.

Each of the `num_envs` grids plays a quota of episodes fixed before play (N split as evenly as
possible: N // num_envs, one more on the first N % num_envs grids) and then stays frozen, so short
episodes are not over-represented (stopping at the first N finished episodes would bias N_step
down), exactly N episodes are played, and the heatmaps count exactly the evaluated episodes.
"""

from __future__ import annotations

import numpy as np
import torch
from tensordict.nn import TensorDictModuleBase, TensorDictSequential
from torchrl.envs.utils import ExplorationType, set_exploration_type

from ..envs import EnvConfig, make_env
from ..senders.base import CommSlotsOnly

PERCENTILES = (5, 25, 50, 75, 95)
LIVE = "_live"  # [B] bool: the grid has not yet played its quota
# A team's episode keys per robot (TeamEnv): the slot it docked (the episode's last if never), whether
# it did, and the targets it visited (muling).
TEAM_KEYS = ("robot_n_step", "robot_docked", "robot_targets")


def team_keys(env_cfg: EnvConfig) -> tuple[str, ...]:
    """The per-robot keys a run of `env_cfg` records: none for one robot; a team's targets on muling only."""
    if env_cfg.n_robots == 1:
        return ()
    return TEAM_KEYS if env_cfg.task == "muling" else tuple(k for k in TEAM_KEYS if k != "robot_targets")


def evaluation_seed(seed: int) -> int:
    """The seed of a run's test grids: they differ from every training chunk's (trainer.chunk_seed)."""
    return (seed + 1_000_003) % (2**31)


def block_information(by_robot: torch.Tensor) -> float | None:
    """I(R; D) / H(R) of the deliveries' joint counts [robot's block R, delivered block D]: what the
    delivered block says about where the robot is. 1 when D names R (CC), 0 when D ignores R (one
    fixed buoy, a random block); None without deliveries or with the robot always in one block."""
    from scipy.stats import entropy

    p = by_robot.cpu().double().numpy()
    h_r = entropy(p.sum(1))
    if p.sum() == 0 or h_r <= 0:
        return None
    mutual = h_r + entropy(p.sum(0)) - entropy(p.ravel())
    return float(np.clip(mutual / h_r, 0.0, 1.0))


def summarize(n_step: np.ndarray, success: np.ndarray, tx: np.ndarray, coll: np.ndarray, K_p: int) -> dict:
    comm_slots = np.ceil(n_step / K_p).sum()
    out = {
        "episodes": int(n_step.size),
        "n_step_mean": float(n_step.mean()),
        **{f"n_step_p{p}": float(np.percentile(n_step, p)) for p in PERCENTILES},
        "success_rate": float(success.mean()),
        "transmissions_per_comm_slot": float(tx.sum() / max(comm_slots, 1)),
        "collisions_per_comm_slot": float(coll.sum() / max(comm_slots, 1)),
    }
    return out


class RepeatCounter:
    """On the centralized channel: of the blocks sent after an episode's first, the share that is the
    block the same grid sent at its previous communication slot (what a sender does when a
    link loses packets: send the block again, or move on). Read from the sender's actions, so the
    env's counters, and the fused step, stay as they are."""

    def __init__(self, num_envs: int, device):
        self.last = torch.full((num_envs,), -1, dtype=torch.long, device=device)
        self.repeats = torch.zeros((), dtype=torch.long, device=device)
        self.sent = torch.zeros((), dtype=torch.long, device=device)

    def observe(self, td, live: torch.Tensor) -> None:
        sent = td.get(("sensors", "comm_slot"))[:, 0, 0] & live
        block = td.get(("sensors", "action"))[:, 0]
        after_first = sent & (self.last >= 0)  # the episode's first block repeats nothing
        self.repeats += (after_first & (block == self.last)).sum()
        self.sent += after_first.sum()
        self.last = torch.where(sent, block, self.last)

    def episode_ended(self, done: torch.Tensor) -> None:
        self.last = self.last.masked_fill(done, -1)

    def rate(self) -> float:
        return float(self.repeats) / max(int(self.sent), 1)


class OnLiveGrids(TensorDictModuleBase):
    """Runs a deterministic policy module only on the grids still playing their quota (`LIVE`).

    A grid that has played its quota stays frozen, and the env ignores its actions; near the end of
    an evaluation most grids are (of 10 000 episodes on 1 000 grids, 25-40 % of the grid-slots), so
    the networks need not run there. Frozen grids get zeros. Not for what draws random numbers per
    grid (ALOHA, RC, the random robot: `stochastic`): on fewer grids the live ones would draw others.
    """

    def __init__(self, module: TensorDictModuleBase):
        super().__init__()
        self.module = module
        self.in_keys, self.out_keys = [*module.in_keys, LIVE], list(module.out_keys)

    def forward(self, tensordict):
        live = tensordict.get(LIVE, None)
        if live is None or bool(live.all()):
            return self.module(tensordict)
        rows = live.nonzero().squeeze(-1)
        out = self.module(tensordict.select(*self.module.in_keys)[rows])
        for key in self.out_keys:
            part = out.get(key)
            full = torch.zeros((tensordict.shape[0], *part.shape[1:]), dtype=part.dtype, device=part.device)
            full[rows] = part
            tensordict.set(key, full)
        return tensordict


def target_split(targets: np.ndarray) -> dict:
    """How a team shared the targets, from each episode's visits per robot [episodes, L]: each
    robot's mean per episode; the lead robot's share of an episode's visits (1/L: an even split, 1:
    one robot visits them all; None when no episode had a visit); how often every robot visited one."""
    total = targets.sum(1)
    some = total > 0
    lead = float((targets.max(1)[some] / total[some]).mean()) if some.any() else None
    return {"robot_targets_mean": targets.mean(0).tolist(), "target_lead_share": lead,
            "targets_every_robot_rate": float((targets > 0).all(1).mean())}


@torch.no_grad()
def robot_sending(arr: dict) -> dict:
    """Per robot: its messages per episode, sent and delivered, and how often it sends at a
    communication slot when its view holds news for a teammate and when it does not (None where it
    never had such a slot). A sender that reads its view sends more with news; ALOHA sends alike."""
    total = {k: arr[k].sum(0) for k in arr if k.startswith("robot_") and k not in TEAM_KEYS}
    plain_slots = total["robot_comm_slots"] - total["robot_news_slots"]
    plain_tx = total["robot_transmissions"] - total["robot_news_transmissions"]
    rate = lambda tx, slots: [float(t / n) if n else None for t, n in zip(tx, slots)]  # noqa: E731
    return {"robot_transmissions_mean": arr["robot_transmissions"].mean(0).tolist(),
            "robot_deliveries_mean": arr["robot_deliveries"].mean(0).tolist(),
            "robot_news_share": rate(total["robot_news_slots"], total["robot_comm_slots"]),
            "robot_send_rate_with_news": rate(total["robot_news_transmissions"], total["robot_news_slots"]),
            "robot_send_rate_without_news": rate(plain_tx, plain_slots)}


def evaluate(
    env_cfg: EnvConfig,
    robot: TensorDictModuleBase | str,
    sender: TensorDictModuleBase,
    n_episodes: int,
    num_envs: int,
    seed: int,
    device: str = "cpu",
    backend: str = "auto",
) -> dict:
    """`robot` is a policy module or a planner's name, "oracle" or "belief" (planners need the env
    they plan in, so they are built here)."""
    num_envs = max(1, min(num_envs, n_episodes))
    env = make_env(env_cfg, num_envs=num_envs, device=device, seed=seed, record_heatmaps=True, backend=backend)
    extra = torch.arange(num_envs, device=env.device) < n_episodes % num_envs
    quota = n_episodes // num_envs + extra.long()
    if isinstance(robot, str):
        from ..planners import PLANNERS

        if robot not in PLANNERS:
            raise ValueError(f"robot={robot!r} is unknown: choose a policy module or one of {sorted(PLANNERS)}")
        robot = PLANNERS[robot](env)
    elif not getattr(robot, "stochastic", False):  # only where a grid still plays (a planner reads the whole env)
        robot = OnLiveGrids(robot)
    if isinstance(sender, CommSlotsOnly):  # learned senders are greedy here
        sender = OnLiveGrids(sender)
    policy = TensorDictSequential(robot, sender)
    played = torch.zeros(num_envs, dtype=torch.long, device=env.device)
    link = ("deliveries", "lost", "delayed") if env.link is not None else ()  # the link's counters
    team = team_keys(env_cfg)
    team += tuple(getattr(env, "send_counts", ()))  # robots that send (TeamEnv): per robot
    rows = {k: [] for k in ("n_step", "success", "transmissions", "collisions", *link, *team)}
    repeats = RepeatCounter(num_envs, env.device) if env.channel.action_is_block else None
    td, live = env.reset(), played < quota
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        while bool(live.any()):
            policy(td.set(LIVE, live))
            if repeats is not None:
                repeats.observe(td, live)
            nxt = env.step(td).get("next")
            done = nxt.get("done").squeeze(-1) & live
            if repeats is not None:
                repeats.episode_ended(done)
            if done.any():
                ep = nxt.get("episode")[done]
                for k in rows:
                    rows[k].append(ep.get(k).squeeze(-1).cpu())
                played += done.long()
                live = played < quota
                again = done & live
                if again.any():
                    nxt.set("_reset", again[:, None])
                    nxt = env.reset(nxt)
            td = nxt.exclude("_reset")
    arr = {k: torch.cat(v).numpy().astype(float) for k, v in rows.items()}
    out = summarize(arr["n_step"], arr["success"], arr["transmissions"], arr["collisions"], env_cfg.K_p)
    if link:  # deliveries the channel made, and of them lost on the link and delivered late
        out.update({f"link_{k}": int(arr[k].sum()) for k in link})
        out["link_loss_rate"] = out["link_lost"] / max(out["link_deliveries"], 1)
    if repeats is not None:
        out["block_repeat_rate"] = repeats.rate()
    if team:  # per robot: the median slot it docked (the episode's last when it never did) and how often it did
        out["robot_n_step_p50"] = np.median(arr["robot_n_step"], 0).tolist()
        out["robot_docked_rate"] = arr["robot_docked"].mean(0).tolist()
    if "robot_targets" in arr:  # muling: do the robots split the targets?
        out.update(target_split(arr["robot_targets"]))
    if "robot_transmissions" in arr:  # robots that send: per robot, over the test episodes
        out.update(robot_sending(arr))
    heat = env.heatmaps()
    out["heatmap_visits"] = (heat["visits"] / heat["visits"].sum().clamp(min=1)).cpu().tolist()
    out["heatmap_blocks"] = (heat["blocks"] / heat["blocks"].sum().clamp(min=1)).cpu().tolist()
    by_robot = heat["blocks_by_robot_block"]
    delivered = by_robot.sum().item()
    out["heatmap_blocks_by_robot_block"] = (by_robot / max(delivered, 1)).cpu().tolist()
    # Share of the deliveries that were the block the robot was in when it was sent: 1 for CC,
    # about 1/C for a sender that ignores the robot; None without deliveries.
    out["robot_block_share"] = by_robot.trace().item() / delivered if delivered > 0 else None
    out["robot_block_information"] = block_information(by_robot)
    out["n_step_all"] = arr["n_step"].astype(int).tolist()
    return out
