# DJCC: 9 buoys on a collision channel, each learning transmit/silent for its own block.
# Round 1 robot phase: every buoy transmits with probability 1/G (SPEC).
name: djcc
channel: distributed
learn_sensors: true
sender: aloha
aloha_p: null
