# budget=smoke's learner, for robot.* and sensors.*: a small replay buffer that fills in seconds.
batch_size: 32
updates_per_batch: 1
warmup: 64
buffer_size: 4096
