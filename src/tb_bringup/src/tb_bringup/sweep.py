"""Where a sweep's runs execute: local processes, or Ray tasks (a local Ray started in this process, or a cluster
joined with --address). The runners (fig4, fig6) build the tasks; this module only submits them and reports each
as it ends. A task is a module-level function and its arguments, and writes into its own run folder, which it
resumes from when it is run again: Ray runs a task again when its worker dies (max_retries), and a sweep started
again skips what is finished.
"""

from __future__ import annotations

import json
import os
import socket
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from tb_common.config import ConfigError

EXECUTORS = ("local", "ray")
FORMAT = 2  # of a sweep folder's files; 1: the folders written before sweep.json recorded it
ADDRESS_TIMEOUT = 5.0  # s for a Ray address to accept a connection
RETRIES = 3  # runs of a task again after its worker died
T = TypeVar("T")


@dataclass(frozen=True)
class Task:
    fn: Callable[..., str]
    args: tuple
    name: str
    threads: bool = False  # a graph run: waits on its own roslaunch, so a local thread (not a process) runs it
    env: dict[str, str] = field(default_factory=dict)


def groups(runs: list[T], jobs: int, population: int | None) -> list[list[T]]:
    """Runs split into populations of `population` members (None: as evenly as the jobs allow)."""
    if not runs:
        return []
    size = population or -(-len(runs) // jobs)
    return [runs[i : i + size] for i in range(0, len(runs), size)]


def population_size(text: str) -> int | None:
    """--population: a positive integer, or 'auto'."""
    if text == "auto":
        return None
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise ConfigError(f"--population: expected a positive integer or 'auto', got {text!r}")
    return value


def claim_folder(out: Path) -> None:
    """A sweep folder holds one format: refuse one another version wrote, and record ours in a new one."""
    path = out / "sweep.json"
    if path.exists():
        try:
            found = json.loads(path.read_text()).get("format")
        except (OSError, ValueError, AttributeError) as exc:
            raise ConfigError(f"{path}: not a sweep record ({exc}); choose another --out") from None
    else:
        found = 1 if out.exists() and any(out.iterdir()) else None
    if found is not None and found != FORMAT:
        raise ConfigError(
            f"{out}: written by an incompatible version (sweep format {found}, this version writes {FORMAT}); "
            f"choose another --out"
        )
    out.mkdir(parents=True, exist_ok=True)
    if not path.exists():
        path.write_text(json.dumps({"format": FORMAT}) + "\n")


def check_executor(executor: str, address: str | None) -> None:
    """Before anything starts: a known executor, and a Ray address that answers."""
    if executor not in EXECUTORS:
        raise ConfigError(f"--backend {executor!r}: expected one of {EXECUTORS}")
    if address is None:
        return
    if executor != "ray":
        raise ConfigError(f"--address {address}: only with the ray backend")
    host, _, port = address.rpartition(":")
    if not host or not port.isdigit():
        raise ConfigError(f"--address {address!r}: expected HOST:PORT (a Ray head: `ray start --head`)")
    try:
        socket.create_connection((host, int(port)), timeout=ADDRESS_TIMEOUT).close()
    except OSError as exc:
        raise ConfigError(
            f"--address {address}: no Ray cluster answers within {ADDRESS_TIMEOUT:.0f} s ({exc.strerror or exc})"
        ) from None


def _run(task: Task) -> str:
    os.environ.update(task.env)
    return task.fn(*task.args)


def run(tasks: Sequence[Task], executor: str, jobs: int, address: str | None = None) -> Iterator[str]:
    """Each task's result line as it ends."""
    if not tasks:
        return
    if executor == "ray":
        yield from _run_ray(tasks, jobs, address)
        return
    pool: Executor = (
        ThreadPoolExecutor(max_workers=jobs) if all(t.threads for t in tasks) else ProcessPoolExecutor(jobs)
    )
    with pool:
        for f in as_completed([pool.submit(_run, t) for t in tasks]):
            yield f.result()


def _run_ray(tasks: Sequence[Task], jobs: int, address: str | None) -> Iterator[str]:
    import ray

    started_here = not ray.is_initialized()
    if started_here:
        # Ray starts its workers at nice 15: beside anything else busy they crawl (a worker's torch import took 78 s
        # with two training processes on this machine's 2 cores). The sweep's runs are the work here.
        os.environ.setdefault("RAY_worker_niceness", "0")
        options: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
        # A local Ray gets --jobs CPUs; a cluster has its own
        ray.init(address=address, **options) if address else ray.init(num_cpus=jobs, **options)
    try:
        # One BLAS thread in every worker, as in the local processes (the runners start with it): the products'
        # rounding follows the thread count, so a run's numbers would otherwise depend on the node it landed on.
        one_thread = {"env_vars": {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}}
        remote = ray.remote(num_cpus=1, max_retries=RETRIES, runtime_env=one_thread)(_run)
        refs = {remote.remote(t): t for t in tasks}
        while refs:
            done, _ = ray.wait(list(refs), num_returns=1)
            task = refs.pop(done[0])
            try:
                yield ray.get(done[0])
            except ray.exceptions.RayError as exc:
                raise RuntimeError(f"{task.name}: {type(exc).__name__} after {RETRIES} retries: {exc}") from None
    finally:
        if started_here:
            ray.shutdown()
