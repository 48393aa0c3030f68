"""Studies: sets of runs (or of evaluations) as one Hydra multirun, kept, compared and reported.

config.py (a run's place in a study; the train command's schema), training_study.py (plan, keep,
collect, the callback), evaluation_study.py, compare.py, report.py (a sweep's table), page.py and
curves.py (a study's page), seed_stats.py, and the paper-specific summaries reproduction.py and
link_study.py.
"""
