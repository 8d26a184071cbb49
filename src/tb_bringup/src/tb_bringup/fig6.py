"""Fig. 6 reproduced in simulation: DQL behind the DWA arbiter vs DQL alone in maze_physical.

    python -m tb_bringup.fig6 --backend inprocess --noise gazebo --seeds 10 --episodes 77 --out runs/fig6

The physical experiment's protocol (§5): a map is built first with tb_slam (on the maze tour, with the chosen noise
profile), then each run trains from scratch for 77 episodes on that map, localizing with tb_slam; both arms are reset
by the arbiter's drive home, and when a drive home fails the simulator's reset teleports the robot (counted). The
DQL-alone arm is the same loop with the takeover distance at 0, so only the takeover differs. After training, each
run's final checkpoint is evaluated greedily (ε 0, arbiter off). `--map-source world` replaces the map and the
localization with the world's raster and ground-truth map -> odom.

Backends: `inprocess` runs tb_bringup.assist_env (the simulator, tb_slam and tb_dwa_core in one deterministic
loop per run: the same seed gives the same numbers), the runs of a job trained as one population (their learners'
updates batched, each run's numbers the ones it gives alone); `graph` runs assist.launch (every part a real node,
its own ROS master per run). Both write DIR/<arm>/seed_<k>/ (metrics.csv, resets.json, checkpoint.pt, eval.csv) and
DIR/fig6_summary.json; finished runs are left alone.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import os
import platform
import signal
import subprocess
import sys
import time
from datetime import UTC, datetime
from pathlib import Path

import yaml

from tb_bringup import sweep
from tb_bringup.analyze import plot_fig6
from tb_bringup.assist_env import arbiter_params
from tb_bringup.assist_train import EVALUATIONS, AssistRun, evaluate, run_group
from tb_bringup.blas import reexec_with_one_blas_thread
from tb_bringup.fig6_summary import ARMS, STEP_MATCHED, episodes_done, step_budget, summarize, write_summary
from tb_bringup.results import markdown_table, read_metrics
from tb_common.config import ConfigError, merge
from tb_common.paths import share
from tb_dql_agent.config import METHODS
from tb_stage_sim.config import noise_profiles
from tb_stage_sim.world import WorldError

PAPER = {"DQL + DWA": 28, "DQL alone": 2}  # Fig. 6: cumulative goals after 77 episodes on the robot
# The arbiter's hand-back (config/dwa.yaml over which these go): ours, and §3.4 read literally ("only activated when
# the DQL agent is close to an obstacle (≤ 17 cm) … at each step"): the DQN drives again on the first scan beyond it
HAND_BACK: dict[str, dict] = {
    "ours": {},
    "paper": {"release_margin": 0.0, "release_scans": 1, "max_assist_steps": 0},
}
STEP_CAP = 100  # a step-matched run's episode cap, × --episodes: its step budget ends it long before
LOCALIZATION = {"saved": "saved_map", "world": "ground_truth", "truth": "perfect", "slam": "slam_mapping"}


def arm_takeover(arm: str, distance: float | None = None) -> float:
    """The arm's takeover distance: `distance` (default config/dwa.yaml's) for DQL + DWA, 0 for DQL alone."""
    if arm != "dql_dwa":
        return 0.0
    return arbiter_params().takeover_distance if distance is None else distance


def arm_lookahead(arm: str, lookahead: float | None = None) -> float:
    """The arm's takeover look-ahead (s): `lookahead` (default config/dwa.yaml's) for DQL + DWA, 0 for DQL alone."""
    if arm != "dql_dwa":
        return 0.0
    return arbiter_params().takeover_lookahead if lookahead is None else lookahead


def machine() -> str:
    """The CPU's model name and its core count, as /proc/cpuinfo and the OS give them (results depend on neither,
    their times do)."""
    model = platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{os.cpu_count()} × {model}"


def arm_overrides(args: argparse.Namespace, arm: str) -> dict:
    """--overrides, and for the DQL + DWA arm --assisted-overrides merged over them (a learner option that reads the
    arbiter's takeovers, given to the arm that has them)."""
    over = yaml.safe_load(args.overrides) or {}
    if arm == "dql_dwa":
        over = merge(over, yaml.safe_load(args.assisted_overrides) or {})
    return over


def code_version() -> str | None:
    try:
        done = subprocess.run(
            ["git", "describe", "--always", "--dirty", "--tags"],
            cwd=share("tb_bringup"),
            capture_output=True,
            text=True,
            timeout=10,
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    return done.stdout.strip() or None


# --- the map ---------------------------------------------------------------------------------------------------
def build_map_inprocess(out: Path, noise: str, seed: int = 0) -> Path:
    """tb_slam mapping on the maze tour in-process (mapping.launch's twin), saved as map_saver does."""
    from tb_bringup.assist_train import slam_localization_config
    from tb_bringup.slam_tour import run_tour
    from tb_slam.mapio import save_map
    from tb_stage_sim.config import noise_profile
    from tb_stage_sim.driver import MAZE_LOOP
    from tb_stage_sim.world import load_world

    base = out / "map" / "maze"
    if not base.with_suffix(".yaml").exists():
        base.parent.mkdir(parents=True, exist_ok=True)
        sim_config = noise_profile(noise)
        mapping = run_tour(load_world("maze_physical"), MAZE_LOOP, slam_localization_config(), sim_config, seed=seed)
        save_map(base, mapping.slam.occupancy(), mapping.slam.spec)
    return base.with_suffix(".yaml")


def _die_with_parent() -> None:
    """In the child: SIGTERM when the process that started it dies (a sweep's worker killed: its graph goes too)."""
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def roslaunch(args: list[str], port: int, log: Path, timeout: float) -> int:
    """One roslaunch with its own master on `port` and its own ROS_HOME (runs in parallel never share a graph)."""
    env = {
        **os.environ,
        "ROS_MASTER_URI": f"http://127.0.0.1:{port}",
        "ROS_HOME": str(log.parent / "ros_home"),
        "ROS_LOG_DIR": str(log.parent / "ros_log"),
    }
    log.parent.mkdir(parents=True, exist_ok=True)
    with open(log, "w") as f:
        proc = subprocess.Popen(
            ["roslaunch", "-p", str(port), *args],
            stdout=f,
            stderr=subprocess.STDOUT,
            env=env,
            preexec_fn=_die_with_parent,
        )
        try:
            return proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.terminate()
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
            return -1


def build_map_graph(out: Path, noise: str, port: int, seed: int, timeout: float) -> Path:
    base = out / "map" / "maze"
    if not base.with_suffix(".yaml").exists():
        launch = ["tb_bringup", "mapping.launch", f"save:={base}", "real_time_factor:=4"]
        code = roslaunch(
            [*launch, f"seed:={seed}", f"noise:={noise}"],
            port,
            out / "map" / "mapping.log",
            timeout,
        )
        if code != 0 or not base.with_suffix(".yaml").exists():
            raise RuntimeError(f"mapping failed (exit {code}): see {out / 'map' / 'mapping.log'}")
    return base.with_suffix(".yaml")


# --- one run ---------------------------------------------------------------------------------------------------
def run_dir(out: Path, arm: str, seed: int) -> Path:
    return out / arm / f"seed_{seed}"


def run_graph(args: argparse.Namespace, arm: str, seed: int, map_yaml: Path | None, port: int) -> str:
    run = run_dir(Path(args.out), arm, seed)
    common = [
        "tb_bringup",
        "assist.launch",
        f"world:={args.world}",
        "home:=[{}, {}]".format(*home_xy(args)),
        f"noise:={args.noise}",
        f"seed:={seed}",
        f"method:={args.method}",
        f"map_source:={args.map_source}",
        f"overrides:={json.dumps(arm_overrides(args, arm))}",
        *([f"map:={map_yaml}"] if map_yaml is not None else []),
    ]
    train = [
        *common,
        f"episodes:={args.episodes}",
        f"out:={run}",
        f"takeover_distance:={arm_takeover(arm, args.takeover_distance)}",
        f"takeover_lookahead:={arm_lookahead(arm, args.takeover_lookahead)}",
    ]
    train += ["resume:=true", *(["record:=true"] if args.record else [])]
    started = time.monotonic()
    code = roslaunch(train, port, run / "launch.log", args.timeout)
    done = episodes_done(run)
    if done >= args.episodes and args.eval_episodes > 0 and not (run / "eval.csv").exists():
        # the final checkpoint, greedy, with the arbiter only driving home
        evaluate = [*common, f"episodes:={args.eval_episodes}", f"out:={run / 'eval'}", "takeover_distance:=0.0"]
        roslaunch([*evaluate, f"evaluate:={run / 'checkpoint.pt'}"], port, run / "eval.log", args.timeout)
        if (run / "eval" / "eval.csv").exists():
            (run / "eval" / "eval.csv").replace(run / "eval.csv")
    status = "ok" if done >= args.episodes else f"incomplete (exit {code}, see {run / 'launch.log'})"
    return f"{ARMS[arm]} seed {seed}: {done} episodes in {time.monotonic() - started:.0f} s, {status}"


def inprocess_run(
    args: argparse.Namespace, arm: str, seed: int, map_yaml: Path | None, step_budget: int = 0
) -> AssistRun:
    """One run of the arm; a step-matched one trains until its agent steps reach `step_budget`."""
    return AssistRun(
        seed=seed,
        episodes=args.episodes * STEP_CAP if step_budget else args.episodes,
        step_budget=step_budget,
        world=args.world,
        home=home_xy(args),
        takeover_distance=arm_takeover(arm, args.takeover_distance),
        noise=args.noise,
        method=args.method,
        localization=LOCALIZATION[args.map_source],
        map_yaml=str(map_yaml or ""),
        eval_episodes=args.eval_episodes,
        evaluations=tuple(args.evaluations),
        overrides=arm_overrides(args, arm) or None,
        dwa_overrides={
            **HAND_BACK[args.hand_back],
            **(yaml.safe_load(args.dwa_overrides) or {}),
            **({"takeover_lookahead": args.takeover_lookahead} if args.takeover_lookahead is not None else {}),
        }
        or None,
    )


def run_inprocess(runs: list[tuple[AssistRun, str, Path]]) -> str:
    """These runs in this process: the unfinished ones trained as one population, then every greedy evaluation not
    written yet (a finished run from before it was added gets just that)."""
    lines, train = [], []
    for run, arm, out in runs:
        if (out / "run.json").exists() and (run.step_budget or episodes_done(out) >= run.episodes):
            steps, wall = evaluate(run, out)
            lines.append(
                f"{ARMS[arm]} seed {run.seed}: greedy evaluations only, {wall:.0f} s ({steps} simulator steps)"
            )
        else:
            train.append((run, arm, out))
    if train:
        infos = run_group([(run, out) for run, _, out in train])
        for (run, arm, _), info in zip(train, infos, strict=True):
            lines.append(
                f"{ARMS[arm]} seed {run.seed}: {run.episodes} episodes in {info['train_wall']:.0f} s "
                f"({info['sim_steps']} simulator steps; a population of {info['population']}), greedy evaluation "
                f"{info['eval_wall']:.0f} s"
            )
    return "\n".join(lines)


# --- the table -------------------------------------------------------------------------------------------------
def table(summary: dict) -> str:
    def interval(arm: dict) -> str:
        lo, hi = arm["goals_ci95"]
        return f"{arm['goals_mean']:.1f} [{lo:.1f}, {hi:.1f}]" if arm["seeds"] > 1 else f"{arm['goals_mean']:.1f}"

    def number(value, digits: int = 2) -> str:
        return "—" if value is None else f"{value:.{digits}f}" if isinstance(value, float) else str(value)

    rows = []
    for key, arm in summary["arms"].items():
        label = ARMS[key]
        rows.append(
            {
                "arm": label,
                "runs": str(arm["seeds"]),
                "episodes": str(arm["episodes"]),
                "cumulative goals (mean [95% CI])": interval(arm),
                "paper (robot)": str(PAPER.get(label, "")),
                "goals on DWA steps": number(arm["goals_on_dwa_steps"], 1),
                "collision episodes": number(arm["collision_episode_fraction"]),
                "contacts": number(arm["contacts"]),
                "takeovers / episode": number(arm["takeovers_per_episode"]),
                "DWA steps / episode": number(arm["dwa_steps_per_episode"], 1),
                "DWA share": number(arm["dwa_step_share"]),
                "drive-home failures → teleport": f"{number(arm['drive_home_failures'])} of "
                f"{number(arm['drive_home_attempts'])}",
                "greedy goals (ε 0, no DWA)": number(arm["greedy_goals_mean"], 1),
                "greedy collision episodes": number(arm["greedy_collision_fraction"]),
                "DWA share, last fifth": number((arm.get("dwa_share_by_fifth") or [None])[-1]),
                "greedy behind the DWA: goals, DWA share": f"{number(arm.get('greedy_assisted_goals_mean'), 1)}, "
                f"{number(arm.get('greedy_assisted_dwa_step_share'))}",
            }
        )
    return markdown_table(rows)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--backend", default="inprocess", choices=("inprocess", "graph"))
    p.add_argument("--out", default="runs/fig6", help="map/, DIR/<arm>/seed_<k>/, fig6_summary.json, fig6.png")
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--episodes", type=int, default=77, help="the paper's physical run: 77")
    p.add_argument("--eval-episodes", type=int, default=20, help="greedy episodes of each final checkpoint (0: none)")
    p.add_argument(
        "--evaluations",
        nargs="+",
        default=list(EVALUATIONS),
        choices=list(EVALUATIONS),
        help="in-process: the greedy evaluations of each final checkpoint, alone: the arbiter off (eval.csv, the "
        "protocol's), assisted: behind the arbiter (eval_assisted.csv); default both. The graph plays alone's",
    )
    p.add_argument(
        "--arms",
        nargs="+",
        default=["dql_dwa", "dql"],
        choices=list(ARMS),
        help="dql_dwa, dql (default both); dql_steps: DQL alone trained for as many agent steps as dql_dwa's run of "
        "the same seed (in-process; trained after it)",
    )
    p.add_argument("--world", default="maze_physical", help="a shipped world's name or a world YAML's path")
    p.add_argument("--home", help="X,Y (m, map frame): where drive home goes (default: the world's spawn)")
    p.add_argument(
        "--hand-back",
        default="ours",
        choices=tuple(HAND_BACK),
        help="ours: config/dwa.yaml's hysteresis (beyond 0.22 m on 2 scans, or after 50 DWA steps); paper: the DWA "
        "drives only while the closest return is within the takeover distance (in-process)",
    )
    p.add_argument("--method", default="dynamic", choices=METHODS)
    p.add_argument(
        "--map-source",
        default="saved",
        choices=tuple(LOCALIZATION),
        help="saved: map built first, then localization (default); world: ground-truth raster and map -> odom; "
        "truth: the world's raster and perfect localization (in-process only: odometry noise drifts the static "
        "map -> odom of world); slam: live SLAM (graph only)",
    )
    p.add_argument("--map", help="an existing map YAML for --map-source saved (default: build OUT/map/maze.yaml)")
    p.add_argument("--noise", default="stress", choices=noise_profiles())
    p.add_argument("--jobs", type=int, default=2, help="runs in parallel (processes, or whole ROS graphs)")
    p.add_argument(
        "--executor", default="local", help="local: this machine; ray: Ray tasks (tb_bringup.sweep), local or --address"
    )
    p.add_argument("--address", help="ray: HOST:PORT of a running cluster (default: a local Ray in this process)")
    p.add_argument(
        "--population",
        default="auto",
        help="in-process: runs per process, trained as one population (default auto: the runs spread over --jobs; "
        "1: one run per process)",
    )
    p.add_argument("--port", type=int, default=11411, help="graph: first ROS master port; job k uses port + k")
    p.add_argument("--timeout", type=float, default=4 * 3600.0, help="graph: wall seconds per run")
    p.add_argument("--overrides", default="{}", help="YAML mapping merged over the training config")
    p.add_argument(
        "--assisted-overrides",
        default="{}",
        help="YAML mapping over --overrides for the DQL + DWA arm only, e.g. {learner: {blocked_distance: 0.17}}",
    )
    p.add_argument(
        "--takeover-distance",
        type=float,
        help="m: the DQL + DWA arm's takeover distance (default: config/dwa.yaml's, the paper's 0.17)",
    )
    p.add_argument(
        "--takeover-lookahead",
        type=float,
        help="s: the DQL + DWA arm's takeover also on where the DQN's command leads this soon (default: "
        "config/dwa.yaml's, 0: the paper's rule on the scan alone; 0.2 for a noisy LiDAR)",
    )
    p.add_argument(
        "--dwa-overrides", default="{}", help="in-process: YAML mapping over config/dwa.yaml (an arbiter variant)"
    )
    p.add_argument("--record", action="store_true", help="graph: record a bag of every run")
    p.add_argument("--plot-only", action="store_true")
    args = p.parse_args(argv)
    if args.backend == "inprocess" and args.map_source == "slam":
        p.error("--map-source slam: only with --backend graph (in-process runs localize on a saved map)")
    if args.backend == "graph" and args.map_source == "truth":
        p.error("--map-source truth: only with --backend inprocess (the graph has no perfect localization)")
    if args.seeds < 1 or args.episodes < 1 or args.jobs < 1 or args.eval_episodes < 0:
        p.error("--seeds, --episodes and --jobs: expected >= 1, --eval-episodes >= 0")
    if args.takeover_distance is not None and not (0.0 < args.takeover_distance < 3.5):
        p.error(f"--takeover-distance: expected a distance in (0, 3.5) m, got {args.takeover_distance}")
    if args.takeover_lookahead is not None and not (0.0 <= args.takeover_lookahead <= 2.0):
        p.error(f"--takeover-lookahead: expected seconds in [0, 2], got {args.takeover_lookahead}")
    for option in ("overrides", "assisted_overrides", "dwa_overrides"):
        text = getattr(args, option)
        try:
            if not isinstance(yaml.safe_load(text) or {}, dict):
                raise yaml.YAMLError("not a mapping")
        except yaml.YAMLError as exc:
            p.error(f"--{option.replace('_', '-')}: expected a YAML mapping, got {text!r} ({exc})")
    try:
        args.population = sweep.population_size(args.population)
    except ConfigError as exc:
        p.error(str(exc))
    if args.backend == "graph" and yaml.safe_load(args.dwa_overrides):
        p.error("--dwa-overrides: only with --backend inprocess (the graph's arbiter reads config/dwa.yaml)")
    if args.backend == "graph" and args.hand_back != "ours":
        p.error("--hand-back: only 'ours' with --backend graph (the graph's arbiter reads config/dwa.yaml)")
    if args.backend == "graph" and STEP_MATCHED in args.arms:
        p.error(f"--arms {STEP_MATCHED}: only with --backend inprocess")
    if STEP_MATCHED in args.arms and "dql_dwa" not in args.arms:
        p.error(f"--arms {STEP_MATCHED}: needs dql_dwa too (its runs set the step budgets)")
    return args


def home_xy(args: argparse.Namespace) -> tuple[float, float]:
    """Where the runs drive home: resolve_world's answer, worked out once (main does it before any run)."""
    if getattr(args, "home_xy", None) is None:
        args.world, args.home_xy = resolve_world(args)
    return args.home_xy


def resolve_world(args: argparse.Namespace) -> tuple[str, tuple[float, float]]:
    """--world and --home checked before any run starts: the world's name or path as given (a WorldError names the
    file and field), and home (default the spawn), which must leave the robot's disc clear of every obstacle."""
    from tb_common import burger
    from tb_stage_sim.world import load_world

    world = load_world(args.world)
    if args.home is None:
        return args.world, (float(world.spawn[0]), float(world.spawn[1]))
    try:
        x, y = (float(v) for v in args.home.split(","))
    except ValueError:
        raise ConfigError(f"--home: expected X,Y in metres, got {args.home!r}") from None
    if not world.is_free(x, y, burger.RADIUS):
        raise ConfigError(
            f"--home: expected a point where the robot's {burger.RADIUS} m disc is clear in {world.source}, got "
            f"{args.home!r} (clearance {world.clearance(x, y):.3f} m)"
        )
    return args.world, (x, y)


def finished(out: Path, arm: str, seed: int, episodes: int) -> bool:
    run = run_dir(out, arm, seed)
    return step_budget(run) is not None if arm == STEP_MATCHED else episodes_done(run) >= episodes


def assisted_steps(out: Path, seed: int) -> int:
    """The agent steps of DQL + DWA's run of this seed: the step-matched control's budget."""
    return int(read_metrics(run_dir(out, "dql_dwa", seed) / "metrics.csv")["steps"].sum())


def run_all(args: argparse.Namespace, out: Path) -> Path | None:
    """The arms' runs not finished yet; the step-matched control after the DQL + DWA runs whose steps it matches."""
    map_yaml = None
    for phase in ([a for a in args.arms if a != STEP_MATCHED], [a for a in args.arms if a == STEP_MATCHED]):
        if phase:
            map_yaml = run_phase(args, out, phase)
    return map_yaml


def run_phase(args: argparse.Namespace, out: Path, arms: list[str]) -> Path | None:
    runs = [(arm, s) for s in range(args.seeds) for arm in arms]
    todo = [(arm, s) for arm, s in runs if not finished(out, arm, s, args.episodes)]
    if args.backend == "inprocess" and args.eval_episodes > 0:
        # a finished run without one of the greedy evaluations (a run from before it was added) gets just that
        todo += [
            (arm, s)
            for arm, s in runs
            if (arm, s) not in todo
            and (run_dir(out, arm, s) / "run.json").exists()
            and not all((run_dir(out, arm, s) / EVALUATIONS[e][0]).exists() for e in args.evaluations)
        ]
    if todo:  # runs to add: the folder must be of this version's format
        sweep.claim_folder(out)
    map_yaml = None
    if args.map_source == "saved":
        if not args.map and args.world != "maze_physical":
            raise ConfigError(
                f"--map-source saved: the mapping tour drives maze_physical only; give --map for {args.world!r} "
                "(a map of it from tb_slam's mapping.launch) or use --map-source world"
            )
        map_yaml = (
            Path(args.map).resolve()
            if args.map
            else build_map_inprocess(out, args.noise)
            if args.backend == "inprocess"
            else build_map_graph(out, args.noise, args.port, 0, 600.0)
        )
        print(f"fig6: map {map_yaml}", flush=True)
    if args.backend == "graph":
        ports = iter(range(args.port, args.port + len(todo) + 1))
        tasks = [
            sweep.Task(run_graph, (args, arm, s, map_yaml, next(ports)), f"{arm} seed {s}", threads=True)
            for arm, s in todo
        ]
    else:
        runs_in = [
            (
                inprocess_run(args, arm, s, map_yaml, assisted_steps(out, s) if arm == STEP_MATCHED else 0),
                arm,
                run_dir(out, arm, s),
            )
            for arm, s in todo
        ]
        tasks = [
            sweep.Task(run_inprocess, (group,), ", ".join(f"{arm} seed {run.seed}" for run, arm, _ in group))
            for group in sweep.groups(runs_in, args.jobs, args.population)
        ]
    for line in sweep.run(tasks, args.executor, args.jobs, args.address):
        print(line, flush=True)
    return map_yaml


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    out = Path(args.out).resolve()
    args.out = str(out)
    map_yaml = None
    try:
        sweep.check_executor(args.executor, args.address)
    except ConfigError as exc:
        print(f"fig6: {exc}", file=sys.stderr)
        return 2
    try:
        args.world, args.home_xy = resolve_world(args)
    except (ConfigError, WorldError) as exc:
        print(f"fig6: {exc}", file=sys.stderr)
        return 2
    if not args.plot_only:
        try:
            map_yaml = run_all(args, out)
        except ConfigError as exc:
            print(f"fig6: {exc}", file=sys.stderr)
            return 2
        except RuntimeError as exc:
            print(f"fig6: {exc}", file=sys.stderr)
            return 2
    protocol = {
        "world": args.world,
        "home": list(home_xy(args)),
        "hand_back": args.hand_back,
        "noise": args.noise,
        "episodes": args.episodes,
        "seeds": args.seeds,
        "backend": args.backend,
        "method": args.method,
        "takeover_distance": {arm: arm_takeover(arm, args.takeover_distance) for arm in args.arms},
        "takeover_lookahead": {arm: arm_lookahead(arm, args.takeover_lookahead) for arm in args.arms},
        "localization": LOCALIZATION[args.map_source],
        "map": None if map_yaml is None else str(map_yaml),
        "reset": "drive home (DWA), teleport when it fails",
        "eval_episodes": args.eval_episodes,
        "evaluations": args.evaluations if args.backend == "inprocess" else ["alone"],
        "dwa_overrides": {**HAND_BACK[args.hand_back], **(yaml.safe_load(args.dwa_overrides) or {})},
        "step_matched": "dql_steps: DQL alone until its agent steps reach DQL + DWA's of the same seed"
        if STEP_MATCHED in args.arms
        else None,
        "overrides": yaml.safe_load(args.overrides) or {},
        "assisted_overrides": yaml.safe_load(args.assisted_overrides) or {},
        "code_version": code_version(),
        "machine": machine(),
        "date": datetime.now(UTC).strftime("%Y-%m-%d"),
    }
    summary, curves = summarize(out, protocol, args.episodes)
    if not summary["arms"]:
        print(f"fig6: no finished runs under {out}", file=sys.stderr)
        return 2
    path = write_summary(summary, out / "fig6_summary.json")
    png = plot_fig6(curves, out / "fig6.png")
    text = table(summary)
    (out / "fig6_table.md").write_text(text + "\n")
    print(path)
    print(png)
    print(text)
    print(json.dumps({k: {m: v for m, v in a.items() if m != "per_seed"} for k, a in summary["arms"].items()}))
    return 0


if __name__ == "__main__":
    reexec_with_one_blas_thread("tb_bringup.fig6")
    sys.exit(main())
