# @package _global_
# The learned sender of the reproduction's CJCC run, seed 1, beside the belief planner
run_dir: experiments/results/reproduce/cjcc_${env.task}_s1
robot: belief
study:
  variant: cjcc_s1
  information: CJCC sender (cjcc_${env.task}_s1)
