"""The filter on the MIT CSAIL log (real SICK data, raw odometry) against Kümmerle et al. 2009's relations.

Prints the relative pose error the way that paper measures it, beside GMapping's published 0.049 m."""

from __future__ import annotations

import argparse
import dataclasses
import os
import time
from pathlib import Path

import numpy as np

from tb_slam.carmen import read_carmen
from tb_slam.config import SlamConfig
from tb_slam.gmapping import GridSlam
from tb_slam.metrics import along_odometry, load_relations, relations_error

# The dataset lives beside the workspace (../shared/datasets); TB_DATASETS overrides where to look.
DATA = Path(os.environ.get("TB_DATASETS", Path(__file__).resolve().parents[4] / "shared" / "datasets")) / "mit-csail"
GMAPPING_PUBLISHED = 0.049  # m, Kümmerle et al. 2009 (RBPF, 50 particles)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=DATA)
    parser.add_argument("--particles", type=int, default=30)
    parser.add_argument("--max-urange", type=float, default=15.0, help="m: the log's 81.9 m no-returns are cut here")
    parser.add_argument("--linear-update", type=float, default=0.25, help="m (TB3: 1.0, tuned for a 3.5 m LDS)")
    parser.add_argument("--angular-update", type=float, default=0.15, help="rad")
    parser.add_argument("--temporal-update", type=float, default=-1.0)
    parser.add_argument("--seeds", type=int, default=1, help="filter seeds 0..N-1; the figures are their mean")
    parser.add_argument("--map", type=Path, default=None, help="write the final map here (map_server YAML + PGM)")
    args = parser.parse_args()

    if not (args.data / "mit-csail.clf").is_file():
        parser.error(f"no mit-csail.clf in {args.data}: pass --data DIR or set TB_DATASETS")
    log = read_carmen(args.data / "mit-csail.clf")
    relations = load_relations(str(args.data / "mit-csail.relations"))
    margin = args.max_urange + 1.0
    lo, hi = log.odometry[:, :2].min(axis=0) - margin, log.odometry[:, :2].max(axis=0) + margin
    config = dataclasses.replace(
        SlamConfig(),
        particles=args.particles,
        max_range=80.0,  # the log's 81.91 m readings are no-returns
        max_urange=args.max_urange,
        linear_update=args.linear_update,
        angular_update=args.angular_update,
        temporal_update=args.temporal_update,
        xmin=float(lo[0]),
        ymin=float(lo[1]),
        xmax=float(hi[0]),
        ymax=float(hi[1]),
    )
    odom_err = relations_error(log.timestamps, log.odometry, relations)
    results, seconds = [], []
    start = time.perf_counter()
    for seed in range(args.seeds):
        slam = GridSlam(config, seed=seed)
        for ranges, odom, stamp in zip(log.ranges, log.odometry, log.timestamps, strict=True):
            beams = slam.beams(ranges, log.angle_min, log.angle_increment, 0.0, 81.91)
            t0 = time.perf_counter()
            if slam.process(odom, stamp, beams) and slam.updates > 1:
                seconds.append(time.perf_counter() - t0)
        key_times, key_poses, key_odom = slam.best_trajectory()
        poses = along_odometry(key_times, key_poses, key_odom, log.timestamps, log.odometry)
        results.append(relations_error(log.timestamps, poses, relations))
        e = results[-1]
        print(
            f"seed {seed}: {slam.updates} updates, {e.count} relations: {e.translation_mean:.4f} +- "
            f"{e.translation_std:.4f} m, {np.degrees(e.rotation_mean):.2f} +- {np.degrees(e.rotation_std):.2f} deg"
        )
        if args.map and seed == 0:
            from tb_slam.mapio import save_map

            save_map(args.map, slam.occupancy(), slam.spec)
    wall = (time.perf_counter() - start) / args.seeds
    slam_err = type(results[0])(*np.mean([dataclasses.astuple(r) for r in results], axis=0))
    print(
        f"raw odometry: {odom_err.translation_mean:.3f} +- {odom_err.translation_std:.3f} m, "
        f"{np.degrees(odom_err.rotation_mean):.2f} deg; GMapping (published): {GMAPPING_PUBLISHED} m"
    )
    print(
        f"rpe_trans_m={slam_err.translation_mean:.4f} rpe_trans_std_m={slam_err.translation_std:.4f} "
        f"rpe_rot_deg={np.degrees(slam_err.rotation_mean):.3f} odom_rpe_trans_m={odom_err.translation_mean:.4f} "
        f"gmapping_published_m={GMAPPING_PUBLISHED} particles={args.particles} max_urange_m={args.max_urange} "
        f"update_ms_median={1000 * np.median(seconds):.1f} wall_s_per_run={wall:.1f} seeds={args.seeds} "
        f"rpe_trans_m_worst={max(r.translation_mean for r in results):.4f}"
    )


if __name__ == "__main__":
    main()
