# Joblib: the sweep's runs in parallel processes on this machine.
# python -m cppomdp_rl -m hydra/launcher=local_parallel +experiment=djcc_muling env.K_p=3,5,10
defaults:
  - joblib
n_jobs: 2
