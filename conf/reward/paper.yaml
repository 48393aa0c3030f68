# @package env
# The paper's reward: ρ at the goal, σ when χ holds, else 0 (the schema's defaults: nothing set here).
