# The sensors' learner at budget=laptop: width 32, and 16 gradient steps per batch for every
# strategy: a sensor phase yields one transition per K_p slots, so each is replayed more.
width: 32
updates_per_batch: 16
