# @package env.link
# Each delivered block is lost with probability p: link=erasure env.link.p=0.5
model: erasure
p: 0.2
