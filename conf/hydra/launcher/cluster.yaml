# SLURM via Submitit: python -m cppomdp_rl -m hydra/launcher=cluster +experiment=djcc_muling env.K_p=3,5,10
# Needs `pip install -e .[slurm]`; edit partition/time for your cluster.
defaults:
  - submitit_slurm
timeout_min: 240
cpus_per_task: 8
gpus_per_node: 0
tasks_per_node: 1
mem_gb: 16
nodes: 1
partition: null
name: ${hydra.job.name}
