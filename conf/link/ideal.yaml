# @package env.link
# The paper's link: every block the channel delivers arrives at once (cppomdp_rl/envs/channels/link.py).
model: ideal
delay: 0
