# @package env
# Data muling: two drifting targets, no obstacles task (paper Appendix); any env.* key can be overridden on the command line
task: muling
