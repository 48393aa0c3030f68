"""The paper's five strategies and a silent benchmark (NC), each one object that owns what makes it that strategy.

A strategy fixes the channel, whether the sensors learn, which predetermined senders it may use
(round 1 of JCC, or the benchmark's only sender) and which sender acts in each phase. The run's
name is `<strategy>_<task>` (`_<L>robots` appended for a team of L robots). A config whose `strategy.*`, `env.channel` or `experiment` keys
contradict the strategy named by `strategy.name` is rejected naming both keys, so that no run is
ever labelled as a strategy it is not (`+experiment=cjcc_muling env.channel=distributed` would
otherwise train DJCC's channel under CJCC's name).
"""

from __future__ import annotations

from dataclasses import dataclass

BLOCK_SENDERS = ("closest", "random", "round_robin", "max_age")  # one block per grid: any channel


@dataclass(frozen=True)
class Strategy:
    name: str
    channel: str
    learn_sensors: bool
    senders: tuple[str, ...]  # the predetermined senders this strategy may use
    about: str

    def run_name(self, task: str, n_robots: int = 1, robots_send: str = "never", delivery: str = "broadcast") -> str:
        return f"{self.name}_{task}{robots_suffix(n_robots, robots_send, delivery)}"

    def check(self, cfg) -> None:
        """Raise a ValueError naming both keys where `cfg` (a TrainConfig) contradicts this strategy."""
        s = cfg.strategy

        def clash(key: str, value, wanted) -> None:
            if value != wanted:
                raise ValueError(f"{key}={value!r} contradicts strategy.name={self.name!r} ({self.about}): "
                                 f"{self.name} needs {key}={wanted!r}")

        clash("strategy.channel", s.channel, self.channel)
        clash("env.channel", cfg.env.channel, self.channel)
        clash("strategy.learn_sensors", s.learn_sensors, self.learn_sensors)
        if s.sender not in self.senders:
            raise ValueError(f"strategy.sender={s.sender!r} contradicts strategy.name={self.name!r} ({self.about}): "
                             f"{self.name} takes strategy.sender in {self.senders}")
        e = cfg.env
        clash("experiment", cfg.experiment, self.run_name(e.task, e.n_robots, e.robots_send, e.delivery))

    def sender_for(self, phase, policies: dict, cfg, seed: int):
        """The sensors' policy in `phase`: the learned sensors' greedy policy (`policies["sensors"]`)
        once they have trained, else this strategy's predetermined sender."""
        from ..senders import make_sender
        from ..senders.base import CommSlotsOnly

        if phase.sensors_from == "learned":
            return CommSlotsOnly(policies["sensors"])
        s = cfg.strategy
        kwargs = {"p": s.aloha_p} if s.sender == "aloha" else {}
        return make_sender(s.sender, cfg.env, seed=seed, **kwargs)


STRATEGIES: dict[str, Strategy] = {s.name: s for s in (
    Strategy("cjcc", "centralized", True, BLOCK_SENDERS, "joint training on the centralized channel"),
    Strategy("djcc", "distributed", True, ("aloha", "silent", *BLOCK_SENDERS),
             "joint training on the distributed collision channel"),
    Strategy("cc", "centralized", False, ("closest",), "the closest block, only the robot learns"),
    Strategy("rc", "centralized", False, ("random",), "a random block, only the robot learns"),
    Strategy("oc", "oracle", False, ("silent",), "the whole map every slot, only the robot learns"),
    Strategy("nc", "distributed", False, ("silent",), "no communication: every buoy silent, only the robot learns"),
)}


PAPER_STRATEGIES = ("cjcc", "djcc", "cc", "rc", "oc")  # the paper's five (NC is this project's floor)


def robots_suffix(n_robots, robots_send: str = "never", delivery: str = "broadcast") -> str:
    """What a team adds to the run's name (conf/config.yaml's ${robots_suffix:...}): cc_muling_2robots;
    with robots that send (env.robots_send) djcc_muling_2robots_aloha or nc_muling_2robots_sending; with
    a scheduled delivery cc_muling_2robots_scheduled."""
    sending = {"never": "", "aloha": "_aloha", "learned": "_sending"}.get(str(robots_send), f"_{robots_send}")
    scheduled = "" if str(delivery) == "broadcast" else f"_{delivery}"
    return "" if int(n_robots) == 1 else f"_{int(n_robots)}robots{sending}{scheduled}"


def strategy_fact(name: str, fact: str):
    """What conf/config.yaml's ${strategy_fact:NAME,FACT} gives: the strategy's `channel`,
    `learn_sensors`, or `sender` (its default predetermined sender, the first it takes). An unknown
    name gives a placeholder, so that `validate` names strategy.name itself (not an interpolation)."""
    if name not in STRATEGIES:
        return False if fact == "learn_sensors" else str(name)
    s = STRATEGIES[name]
    return s.senders[0] if fact == "sender" else getattr(s, fact)


def strategy_of(cfg) -> Strategy:
    name = cfg.strategy.name
    if name not in STRATEGIES:
        raise ValueError(f"strategy.name={name!r} is invalid: must be one of {tuple(STRATEGIES)}")
    return STRATEGIES[name]


__all__ = ["PAPER_STRATEGIES", "Strategy", "STRATEGIES", "robots_suffix", "strategy_fact", "strategy_of"]
