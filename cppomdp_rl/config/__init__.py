"""The run's configuration: the typed schema (schema.py), the strategies it names (strategies.py),
what each key means to a run's comparisons (keys.py) and where the yaml files are (CONF_DIR)."""

from pathlib import Path

from .keys import flatten
from .schema import (MAX_SEED, BudgetConfig, StrategyConfig, TrainConfig, check_device, is_folder_name,
                     register_configs, reject_unknown_keys, to_dataclass, unknown_keys, validate)
from .strategies import STRATEGIES, Strategy, strategy_of

CONF_DIR = Path(__file__).resolve().parents[2] / "conf"  # conf/: the yaml files that fill the schema

__all__ = ["MAX_SEED", "BudgetConfig", "StrategyConfig", "TrainConfig", "check_device", "is_folder_name",
           "register_configs", "reject_unknown_keys", "to_dataclass", "unknown_keys", "validate", "flatten",
           "STRATEGIES", "Strategy", "strategy_of", "CONF_DIR"]
