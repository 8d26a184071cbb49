"""Map and trajectory quality of the scripted maze exploration (mapping.launch's tour, in-process) over seeds."""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from tb_bringup.slam_tour import run_tour
from tb_slam.config import SlamConfig
from tb_slam.grid import GridSpec, resample
from tb_slam.metrics import ate, score_map
from tb_stage_sim.config import noise_profile
from tb_stage_sim.driver import TOURS
from tb_stage_sim.raster import rasterize
from tb_stage_sim.world import load_world


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--tour", default="maze_loop", choices=sorted(TOURS))
    parser.add_argument("--particles", type=int, default=30)
    parser.add_argument("--free-margin", type=float, help="override slam free_margin (m)")
    parser.add_argument("--occ-thresh", type=float, help="override slam occ_thresh")
    args = parser.parse_args()
    world = load_world("maze_physical")
    sim_config = noise_profile("stress")
    truth, (ox, oy) = rasterize(world, 0.05)
    core, _ = rasterize(world, 0.05, core=0.5)
    spec = GridSpec(ox, oy, 0.05, truth.shape[1], truth.shape[0])
    j, i = spec.cell_of(0.0, 0.0)
    rows = []
    config = SlamConfig(particles=args.particles)
    if args.free_margin is not None:
        config = dataclasses.replace(config, free_margin=args.free_margin)
    if args.occ_thresh is not None:
        config = dataclasses.replace(config, occ_thresh=args.occ_thresh)
    for seed in range(args.seeds):
        run = run_tour(world, TOURS[args.tour], config, sim_config, seed=seed)
        s = score_map(resample(run.slam.occupancy(), run.slam.spec, spec), truth, (int(j), int(i)), core=core)
        drift = np.hypot(*(run.odom[:, :2] - run.truth[:, :2]).T)
        rows.append(
            (
                ate(run.estimate, run.truth),
                ate(run.odom, run.truth),
                drift.max(),
                s.f1,
                s.false_free,
                s.coverage,
                s.wall_gaps,
            )
        )
        print(
            f"seed {seed}: slam ATE {rows[-1][0]:.3f} m, odometry ATE {rows[-1][1]:.3f} m (max {drift.max():.3f}), "
            f"wall F1 {s.f1:.3f} (P {s.precision:.3f} R {s.recall:.3f}), false free {s.false_free:.2%} "
            f"(gaps {s.wall_gaps:.2%}), "
            f"coverage {s.coverage:.3f}"
        )
    m = np.mean(rows, axis=0)
    worst_ff = max(r[4] for r in rows)
    print(
        f"slam_ate_m={m[0]:.4f} odom_ate_m={m[1]:.4f} odom_max_drift_m={m[2]:.3f} wall_f1={m[3]:.4f} "
        f"false_free={m[4]:.4f} false_free_worst={worst_ff:.4f} wall_gaps={m[6]:.4f} coverage={m[5]:.3f} "
        f"seeds={args.seeds} "
        f"tour={args.tour} particles={args.particles}"
    )


if __name__ == "__main__":
    main()
