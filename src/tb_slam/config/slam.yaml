# Filter parameters (tb_slam/config.py). Values are TurtleBot3's gmapping_params.yaml unless marked; slam_gmapping's
# own names (maxUrange, linearUpdate, minimumScore, ...) are accepted too, so that file loads as it is.
particles: 30              # TB3: 100. 30 is GMapping's default and keeps an update near 30 ms on 2 cores (docs/method.md)
resample_threshold: 0.5
ogain: 3.0
linear_update: 1.0         # m
angular_update: 0.2        # rad
temporal_update: 0.5       # s
srr: 0.1
srt: 0.2
str: 0.1
stt: 0.2
max_range: 0.0             # 0: the scan's range_max - 0.01, as slam_gmapping
max_urange: 3.0            # m
sigma: 0.05
kernel_size: 1
lstep: 0.05
astep: 0.05
iterations: 5
lsigma: 0.075
lskip: 0
minimum_score: 50.0
xmin: -10.0                # m: fixed map bounds (TB3's initial bounds; never resized)
ymin: -10.0
xmax: 10.0
ymax: 10.0
delta: 0.05
occ_thresh: 0.05           # slam_gmapping: 0.25. Grazing beams along a wall face visit its cells without ending there
free_margin: 0.05          # m, not GMapping: a return does not clear cells within this of its endpoint (range noise
                           # reads a return a little long and would clear the wall face it hit); 0: GMapping
