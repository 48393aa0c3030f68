"""`python -m cppomdp_rl +experiment=djcc_muling [key=value ...]`: the train command (cppomdp_rl/cli/train.py)."""

from .cli.common import hydra_entry
from .cli.train import main

if __name__ == "__main__":
    hydra_entry(main)
