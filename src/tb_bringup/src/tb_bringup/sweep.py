"""Where a sweep's runs execute: local processes, or Ray tasks (a local Ray started in this process, or a cluster
joined with --address). The runners (fig4, fig6) build the tasks; this module only submits them and reports each
as it ends. A task is a module-level function and its arguments, and writes into its own run folder, which it
resumes from when it is run again: Ray runs a task again when its worker dies (max_retries), and a sweep started
again skips what is finished.

On local processes a sweep keeps its workers busy to the end: when one idles with no task left to start, the
population started last (the one with the most work left) is asked to hand on half its members (FileHandoff), and a
task of their own resumes them from the checkpoints they stopped at. A Fig. 4 of 15 runs on 2 cores would otherwise
wait with one core idle for the population of 8 after the one of 7 ends.
"""

from __future__ import annotations

import itertools
import json
import os
import socket
import tempfile
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, ThreadPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from tb_common.config import ConfigError

EXECUTORS = ("local", "ray")
FORMAT = 2  # of a sweep folder's files; 1: the folders written before sweep.json recorded it
ADDRESS_TIMEOUT = 5.0  # s for a Ray address to accept a connection
RETRIES = 3  # runs of a task again after its worker died
POLL_S = 0.5  # between looks at a population's answer to a handoff
T = TypeVar("T")


@dataclass(frozen=True)
class Task:
    fn: Callable[..., str]
    args: tuple
    name: str
    threads: bool = False  # a graph run: waits on its own roslaunch, so a local thread (not a process) runs it
    env: dict[str, str] = field(default_factory=dict)
    # A population that can hand members on: fn also takes handoff= (a FileHandoff's folder), and subset(members)
    # is the task that resumes the members it handed on (indices into its runs)
    subset: Callable[[list[int]], Task] | None = None


class FileHandoff:
    """The channel between a sweep and one running population, a folder both see. The sweep writes `ask`; the
    population takes it and answers in `handed.json` with the members it stopped and checkpointed (an empty list:
    none had enough left)."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.members: list[int] = []  # every member this population handed on

    def ask(self) -> None:
        (self.folder / "ask").touch()

    def answer(self) -> list[int] | None:
        """The members handed on since the ask, once answered; None before."""
        path = self.folder / "handed.json"
        try:
            members = json.loads(path.read_text())["members"]
        except FileNotFoundError:
            return None
        path.unlink()
        return [int(k) for k in members]

    def asked(self) -> bool:
        try:
            (self.folder / "ask").unlink()
        except FileNotFoundError:
            return False
        return True

    def handed(self, members: list[int]) -> None:
        self.members += members
        tmp = self.folder / "handed.json.tmp"
        tmp.write_text(json.dumps({"members": members}))
        tmp.replace(self.folder / "handed.json")  # whole or not at all to the sweep's look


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


def _call(fn: Callable[..., str], args: tuple, kwargs: dict, env: dict[str, str]) -> str:
    os.environ.update(env)
    return fn(*args, **kwargs)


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
    with pool, tempfile.TemporaryDirectory(prefix="tb_sweep_") as channels:
        yield from _run_local(pool, tasks, jobs, Path(channels))


def _run_local(pool: Executor, tasks: Sequence[Task], jobs: int, channels: Path) -> Iterator[str]:
    """At most `jobs` tasks at once; when a worker idles with nothing left to start, a handoff asked of the
    population started last that has not declined, its members' task queued first when it answers."""
    queue = deque(tasks)
    running: dict[Future[str], tuple[Task, FileHandoff | None]] = {}
    names = itertools.count()
    asking: FileHandoff | None = None
    declined: set[Path] = set()

    def take(task: Task, channel: FileHandoff) -> None:
        nonlocal asking
        members = channel.answer()
        if members is None:
            return
        asking = None
        if members and task.subset is not None:
            queue.appendleft(task.subset(members))
        else:
            declined.add(channel.folder)

    while queue or running:
        while queue and len(running) < jobs:
            task = queue.popleft()
            channel = FileHandoff(channels / str(next(names))) if task.subset is not None else None
            kwargs = {"handoff": str(channel.folder)} if channel is not None else {}
            running[pool.submit(_call, task.fn, task.args, kwargs, task.env)] = (task, channel)
        done, _ = wait(list(running), timeout=POLL_S, return_when=FIRST_COMPLETED)
        for future in done:
            task, channel = running.pop(future)
            result = future.result()
            if channel is not None:
                take(task, channel)  # an answer written just before it ended
                if channel is asking:
                    asking = None
            yield result
        if asking is not None:
            task = next(t for t, c in running.values() if c is asking)
            take(task, asking)
        if asking is None and not queue and len(running) < jobs:
            able = [c for _, c in running.values() if c is not None and c.folder not in declined]
            if able:
                asking = able[-1]  # started last: the most work left
                asking.ask()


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
        remote = ray.remote(num_cpus=1, max_retries=RETRIES, runtime_env=one_thread)(_call)
        refs = {remote.remote(t.fn, t.args, {}, t.env): t for t in tasks}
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
