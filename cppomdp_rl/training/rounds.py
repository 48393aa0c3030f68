"""The round scheduler of Sec. IV-C: which group trains in which phase, and what the other does.

JCC (CJCC, DJCC): N_round rounds of (robot phase, sensor phase), then a final robot phase. In a
robot phase the sensors act greedily with their current policy, except in round 1, where they
follow the predetermined sender (SPEC: CC for CJCC, ALOHA p = 1/G for DJCC). In a sensor phase the
robot acts greedily and takes no gradient step. NC benchmarks (CC, RC, OC): one robot phase with
the fixed sender.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Phase:
    index: int  # position in the schedule
    round: int  # 1-based; the final robot phase of JCC has round n_rounds + 1
    group: str  # the trainable group: "robot" or "sensors"
    episodes: int
    sensors_from: str  # in robot phases: "heuristic" or "learned"

    @property
    def tag(self) -> str:
        return f"r{self.round}_{self.group}"


def schedule(learn_sensors: bool, n_rounds: int, robot_episodes: int, sensor_episodes: int,
             final_robot_episodes: int = 0) -> list[Phase]:
    """The phases in order; the final robot phase of JCC has `final_robot_episodes` (0: robot_episodes)."""
    if not learn_sensors:
        return [Phase(0, 1, "robot", robot_episodes, "heuristic")]
    phases: list[Phase] = []
    for r in range(1, n_rounds + 1):
        phases.append(Phase(len(phases), r, "robot", robot_episodes, "heuristic" if r == 1 else "learned"))
        phases.append(Phase(len(phases), r, "sensors", sensor_episodes, "learned"))
    phases.append(Phase(len(phases), n_rounds + 1, "robot", final_robot_episodes or robot_episodes, "learned"))
    return phases


def phases_of(cfg) -> list[Phase]:
    """The schedule of a validated TrainConfig: its strategy and its budget."""
    b = cfg.budget
    return schedule(cfg.strategy.learn_sensors, b.n_rounds, b.robot_episodes, b.sensor_episodes,
                    b.final_robot_episodes)
