# @package env
# Debris avoidance: three walls with drifting openings task (paper Appendix); any env.* key can be overridden on the command line
task: debris
