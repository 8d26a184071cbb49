# A small, quick filter for the bad-input test: every scan is an update.
particles: 5
linear_update: 0.0
angular_update: 0.0
temporal_update: 0.0
xmin: -2.0
ymin: -2.0
xmax: 2.0
ymax: 2.0
