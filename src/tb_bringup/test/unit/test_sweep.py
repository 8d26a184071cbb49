"""Sweeps on Ray (tb_bringup.sweep): a local Ray inside the process, a worker killed mid-run, every run's metrics
exactly once; and the one-line refusals."""

import csv
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import torch

from tb_bringup import fig4, fig6, sweep
from tb_bringup.fig4_variants import load_variants
from tb_common.config import ConfigError
from tb_dql_agent.checkpoint import load_checkpoint

# The replay memory in the checkpoints: a resumed run then continues exactly as an uninterrupted one
TRAIN = (
    "task: {max_steps: 60}\nlearner: {replay_capacity: 5000, target_update: 50}\n"
    "run: {checkpoint_every: 2, save_replay: true}\n"
)


def episodes(path: Path) -> list[int]:
    with open(path, newline="") as f:
        return [int(r["episode"]) for r in csv.DictReader(f)]


def worker_writing_into(folder: Path) -> int | None:
    """The process holding a file open in `folder` (a run's TensorBoard event file stays open while it trains)."""
    for pid in filter(str.isdigit, os.listdir("/proc")):
        if int(pid) == os.getpid():
            continue
        try:
            links = [os.readlink(f"/proc/{pid}/fd/{fd}") for fd in os.listdir(f"/proc/{pid}/fd")]
        except OSError:
            continue
        if any(link.startswith(str(folder) + "/") for link in links):
            return int(pid)
    return None


def test_a_ray_sweep_survives_a_killed_worker_with_every_runs_metrics_once(tmp_path):
    config = tmp_path / "train.yaml"
    config.write_text(TRAIN)
    variant = load_variants(None, str(config)).get("noise_free")
    out = tmp_path / "sweep"
    out.mkdir()
    runs = [("static", 0), ("dynamic", 0), ("scenario", 0)]
    n = 100  # a window of 90 episodes to find and kill the worker in, whatever the /proc scan costs
    tasks = [sweep.Task(fig4.run_group, (str(config), variant, [r], n, str(out)), f"{r[0]}_s{r[1]}") for r in runs]
    graph = ["--backend", "graph", "--map-source", "world", "--noise", "gazebo", "--arms", "dql", "--seeds", "1"]
    graph += ["--episodes", "2", "--eval-episodes", "0", "--out", str(out / "fig6"), "--port", "12951"]
    graph += ["--overrides", "{task: {max_steps: 60}, learner: {replay_capacity: 5000}}"]
    graph_args = fig6.parse_args(graph)
    tasks.append(sweep.Task(fig6.run_graph, (graph_args, "dql", 0, None, 12951), "graph dql seed 0", threads=True))
    lines: list[str] = []
    failed: list[BaseException] = []

    def run_sweep() -> None:
        try:
            lines.extend(sweep.run(tasks, "ray", jobs=2))
        except BaseException as exc:  # reported by the assertion below
            failed.append(exc)

    thread = threading.Thread(target=run_sweep)
    thread.start()
    victim = out / "static_s0"
    worker = killed = None
    deadline = time.monotonic() + 600
    # Scanning /proc takes longer than a short run's window between its first checkpoint and its end, so the worker
    # is found once, and then stopped at each look: between two looks it runs 50 ms, never past the window
    while killed is None and thread.is_alive() and time.monotonic() < deadline:
        if worker is None:
            worker = worker_writing_into(victim) if victim.exists() else None
            time.sleep(0.05)
            continue
        os.kill(worker, signal.SIGSTOP)
        done = episodes(victim / "metrics.csv") if (victim / "metrics.csv").exists() else []
        if (victim / "checkpoint.pt").exists() and 2 <= len(done) < n - 10:
            os.kill(worker, signal.SIGKILL)
            killed = worker
        else:
            os.kill(worker, signal.SIGCONT)
            time.sleep(0.05)
    thread.join(timeout=900)
    assert not failed, failed
    assert killed is not None, "the run ended before a worker could be killed"
    assert len(lines) == 4, lines
    for method, seed in runs:  # the killed run resumed from its checkpoint: each episode once
        assert episodes(out / f"{method}_s{seed}" / "metrics.csv") == list(range(1, n + 1))
    assert episodes(out / "fig6" / "dql" / "seed_0" / "metrics.csv") == [1, 2]
    # what the killed run wrote is what it writes uninterrupted, in a process with one BLAS thread as the sweep's
    # workers have (the products' rounding follows the thread count)
    straight_run = (
        "import sys; from tb_bringup import fig4; from tb_bringup.fig4_variants import load_variants; "
        "fig4.run_group(sys.argv[1], load_variants(None, sys.argv[1]).get('noise_free'), [('static', 0)], "
        "int(sys.argv[2]), sys.argv[3])"
    )
    one_thread = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    argv = [sys.executable, "-c", straight_run, str(config), str(n), str(tmp_path / "straight")]
    subprocess.run(argv, env=one_thread, check=True)
    straight = (tmp_path / "straight" / "static_s0" / "metrics.csv").read_text()
    assert (victim / "metrics.csv").read_text() == straight


def test_an_idle_worker_takes_on_half_of_a_busy_population_and_the_runs_end_as_if_uninterrupted(tmp_path):
    config = tmp_path / "train.yaml"  # no replay memory in the checkpoints: the handoff puts it in its own
    config.write_text(TRAIN.replace("save_replay: true", "save_replay: false"))
    variant = load_variants(None, str(config)).get("noise_free")
    runs, n = [("static", 0), ("dynamic", 0)], 20
    out, straight = tmp_path / "sweep", tmp_path / "straight"
    # the first task ends at once: the second worker idles with nothing left to start
    tasks = [sweep.Task(str, ("quick",), "quick"), fig4.group_task(str(config), variant, runs, n, str(out), 1)]
    lines = list(sweep.run(tasks, "local", jobs=2))
    assert lines[0] == "quick" and len(lines) == 3, lines
    assert any(line.endswith("; handed on static seed 0") for line in lines), lines
    assert any(line.startswith("static seed 0: ") for line in lines), lines  # its own task took it on
    list(sweep.run([fig4.group_task(str(config), variant, runs, n, str(straight), 0)], "local", jobs=1))
    for method, seed in runs:
        a, b = out / f"{method}_s{seed}", straight / f"{method}_s{seed}"
        assert episodes(a / "metrics.csv") == list(range(1, n + 1))
        assert (a / "metrics.csv").read_text() == (b / "metrics.csv").read_text()
        qa, qb = (load_checkpoint(p / "checkpoint.pt")["agent"]["q"] for p in (a, b))
        assert all(torch.equal(qa[k], qb[k]) for k in qb)


@pytest.mark.parametrize(
    "executor,address,message",
    [
        ("slurm", None, r"--backend 'slurm': expected one of \('local', 'ray'\)"),
        ("ray", "127.0.0.1:1", r"--address 127.0.0.1:1: no Ray cluster answers within 5 s"),
        ("ray", "headnode", r"--address 'headnode': expected HOST:PORT"),
        ("local", "127.0.0.1:6379", r"--address 127.0.0.1:6379: only with the ray backend"),
    ],
)
def test_bad_executors_and_addresses_are_refused(executor, address, message):
    with pytest.raises(ConfigError, match=message):
        sweep.check_executor(executor, address)


def test_the_runners_refuse_them_in_one_line_before_anything_starts(tmp_path, capsys):
    out = tmp_path / "out"
    assert fig4.main(["--backend", "slurm", "--out", str(out), "--seeds", "1", "--episodes", "1"]) == 2
    assert fig6.main(["--executor", "ray", "--address", "127.0.0.1:1", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "slurm" in err[0] and "127.0.0.1:1" in err[1]
    assert not out.exists()


def test_a_folder_of_another_sweep_format_is_refused(tmp_path):
    old = tmp_path / "old"
    (old / "static_s0").mkdir(parents=True)  # runs, and no sweep.json: written before the format was recorded
    with pytest.raises(ConfigError, match=r"incompatible version \(sweep format 1, this version writes 2\)"):
        sweep.claim_folder(old)
    new = tmp_path / "new"
    sweep.claim_folder(new)
    sweep.claim_folder(new)  # ours again: fine
    (new / "sweep.json").write_text('{"format": 7}\n')
    with pytest.raises(ConfigError, match=r"sweep format 7"):
        sweep.claim_folder(new)
