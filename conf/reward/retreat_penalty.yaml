# @package env
# The default: the paper's reward, and −σ for a move whose reverse would have satisfied χ, so that
# stepping toward a goal and back earns nothing (docs/fidelity.md, "A step back costs σ"). Without it
# the robot learns to rock (docs/findings.md).
retreat_penalty: true
