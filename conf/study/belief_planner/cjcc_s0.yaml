# @package _global_
# The learned sender of the reproduction's CJCC run, seed 0, beside the belief planner
run_dir: experiments/results/reproduce/cjcc_${env.task}_s0
robot: belief
study:
  variant: cjcc_s0
  information: CJCC sender (cjcc_${env.task}_s0)
