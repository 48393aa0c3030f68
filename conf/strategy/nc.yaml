# NC benchmark: no communication (every buoy silent); the robot knows only its own field of view, and
# learns alone. Not in the paper: the floor that any communication must beat.
name: nc
