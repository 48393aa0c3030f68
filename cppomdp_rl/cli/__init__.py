"""The command lines: train (`python -m cppomdp_rl`, train.py), evaluate, render and report
(`python -m cppomdp_rl.cli.<name>`), and what they share (common.py)."""
