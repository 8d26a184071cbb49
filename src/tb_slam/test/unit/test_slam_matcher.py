import numpy as np
import pytest
from slam_helpers import map_from, scan_at, sensor_of

from tb_common.se2 import wrap_array
from tb_slam import kernels
from tb_slam.grid import GridSpec

SPEC = GridSpec.from_bounds(-1.0, -1.0, 4.0, 3.0, 0.05)
MATCH = {"max_urange": 3.0, "step": 1, "kernel": 1, "sigma": 0.05, "lsigma": 0.075}
POSES = [(0.0, 0.0, 0.0), (1.6, 0.5, 1.5), (2.6, 1.0, -2.0), (0.5, 1.7, 0.3)]
OFFSETS = [(0.04, -0.03, 0.04), (-0.04, 0.05, -0.05), (0.0, 0.06, 0.0), (0.05, 0.0, 0.0)]


def _optimize(cells, start, beams, sigma=0.05):
    match = {**MATCH, "sigma": sigma}
    return kernels.optimize(
        cells,
        SPEC.origin_x,
        SPEC.origin_y,
        SPEC.resolution,
        np.asarray(start, dtype=np.float64),
        sensor_of(),
        beams.ranges,
        beams.cos,
        beams.sin,
        *match.values(),
        0.05,
        0.05,
        5,
    )


@pytest.mark.parametrize("pose", POSES)
@pytest.mark.parametrize("offset", OFFSETS)
def test_matcher_recovers_a_known_pose_offset(maze, pose, offset):
    """With a score sharp enough to see sub-cell errors (sigma 0.01 m^2) the hill climb lands within 1.5 cm."""
    cells = map_from(maze, [pose], SPEC)
    beams = scan_at(maze, pose)
    x, y, th, score = _optimize(cells, np.add(pose, offset), beams, sigma=0.01)
    assert np.hypot(x - pose[0], y - pose[1]) < 0.015
    assert abs(wrap_array(th - pose[2])) < 0.03
    assert score > 0.8 * beams.valid  # almost every beam found its wall again


def test_matcher_with_turtlebot3_parameters(maze):
    """TB3's sigma (0.05 m^2) makes the score nearly flat within a cell: the greedy climb is usually within a cm
    and sometimes stops in a local optimum up to a cell away, as GMapping's does."""
    errors = []
    for pose in POSES:
        cells = map_from(maze, [pose], SPEC)
        beams = scan_at(maze, pose)
        for offset in OFFSETS:
            x, y, th, _ = _optimize(cells, np.add(pose, offset), beams)
            errors.append(np.hypot(x - pose[0], y - pose[1]))
            assert errors[-1] < np.hypot(*offset[:2]) or errors[-1] < 0.01
    assert np.median(errors) < 0.01 and max(errors) < 0.04


def test_score_and_likelihood_peak_at_the_true_pose(maze):
    pose = (0.5, 1.2, 0.3)
    cells = map_from(maze, [pose], SPEC)
    beams = scan_at(maze, pose)

    def evaluate(p):
        lx, ly, lth = kernels.laser_pose(*p, *sensor_of())
        return kernels.match_beams(
            cells, SPEC.origin_x, SPEC.origin_y, SPEC.resolution, lx, ly, lth, beams.ranges, beams.cos, beams.sin,
            *MATCH.values(),
        )  # fmt: skip

    at_truth = evaluate(pose)
    for off in [(0.1, 0, 0), (0, -0.1, 0), (0, 0, 0.1)]:
        elsewhere = evaluate(np.add(pose, off))
        assert at_truth[0] > elsewhere[0] and at_truth[1] > elsewhere[1]


def test_weak_matches_keep_the_sampled_pose(maze):
    """GMapping keeps the odometry pose when the match scores below minimumScore."""
    pose = (0.0, 0.0, 0.0)
    cells = map_from(maze, [pose], SPEC)
    beams = scan_at(maze, pose)
    start = np.array([[0.03, 0.02, 0.02]])
    args = (SPEC.origin_x, SPEC.origin_y, SPEC.resolution, beams.ranges, beams.cos, beams.sin, *MATCH.values())
    for minimum, moved in ((50.0, True), (1e9, False)):
        poses, scores, _, _ = kernels.match_particles(
            cells[None], np.zeros(1, dtype=np.int64), start, sensor_of(), *args, 0.05, 0.05, 5, minimum
        )
        assert scores[0] > 50
        assert (not np.allclose(poses[0], start[0])) == moved
