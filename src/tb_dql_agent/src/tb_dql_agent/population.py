"""Population training: K independent runs in one process, their DQN updates one batched computation.

Each member is a whole Trainer, with its own simulator, replay memory, random streams, ε rule, checkpoint and
files (RunFiles: the same files a run alone writes). What the members share is the memory their networks live in:
the population stacks the K networks' parameters and RMSprop state along a leading axis and rebinds each member's
tensors to views of its slice, so one `fused.td_update` steps all of them while each member's acting, target sync,
checkpoints and evaluation see their own network as before. Members step in turn, each to its next update; their
episodes need not line up.

A population can hand members on (`Handoff`): asked, it stops half its members at their next episode ends and
checkpoints them with their replay memories, so that another process resumes them exactly where they stopped. A
sweep asks when one of its workers idles while a population has the most work left (tb_bringup.sweep).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from typing import Protocol

import numpy as np

from tb_common.config import ConfigError
from tb_dql_agent import fused
from tb_dql_agent.config import TrainConfig
from tb_dql_agent.dropout import dropout_masks
from tb_dql_agent.metrics import EpisodeMetrics
from tb_dql_agent.replay import Batch, ReplayBuffer
from tb_dql_agent.trainer import EpisodeSteps, RunFiles, Trainer

# Bytes a replay slot holds besides its observation: action (int64), reward, done (float32), next slot (int64),
# valid (bool); replay.py
SLOT_OVERHEAD = 8 + 4 + 4 + 8 + 1
MEMORY_MARGIN = 0.9  # of MemAvailable: the simulators, networks and Python itself need the rest
# Episodes a member needs left to be handed on: the checkpoint with its replay memory and a new process's start
# cost seconds, which a member's last few episodes do not repay
HANDOFF_MIN_EPISODES = 20


def replay_bytes(config: TrainConfig) -> tuple[int, int]:
    """(slots, bytes per slot) that one run's replay memory can come to fill: its capacity, or every observation
    of every episode if that is fewer (the arrays are mapped lazily, replay.py)."""
    slots = min(config.learner.replay_capacity, config.run.episodes * (config.task.max_steps + 1))
    itemsize = np.dtype(config.learner.replay_dtype).itemsize
    return slots, (config.task.beams + 4) * itemsize + SLOT_OVERHEAD


def mem_available() -> int:
    """MemAvailable of /proc/meminfo, in bytes."""
    with open("/proc/meminfo") as f:
        for line in f:
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    raise OSError("/proc/meminfo: no MemAvailable line")


def check_memory(configs: list[TrainConfig], available: int | None = None) -> int:
    """Refuse, before anything is allocated, runs whose replay memories together cannot fit; returns the bytes."""
    sizes = [replay_bytes(c) for c in configs]
    need = sum(slots * per_slot for slots, per_slot in sizes)
    available = mem_available() if available is None else available
    if need > MEMORY_MARGIN * available:
        slots, per_slot = max(sizes)
        raise ConfigError(
            f"population: {len(configs)} runs need up to {need / 2**30:.1f} GiB of replay memory (up to {slots:,} "
            f"slots of {per_slot:,} B each), {available / 2**30:.1f} GiB available; train fewer runs at once or "
            f"lower learner.replay_capacity"
        )
    return need


class Population:
    """The stacked networks of K trainers that share a learner configuration."""

    def __init__(self, trainers: list[Trainer]):
        if not trainers:
            raise ConfigError("population: expected at least 1 member, got 0")
        learners = [t.config.learner for t in trainers]
        for t in trainers:
            if not t.learn:
                raise ConfigError(f"population: member seed {t.config.run.seed} does not learn")
            if t.agent.fused is None:
                raise ConfigError(
                    "population: the learner has no batched update (dueling heads and Adam train alone); "
                    "train these runs one per process"
                )
        for t, learner in zip(trainers, learners, strict=True):
            if learner != learners[0]:
                a, b = dataclasses.asdict(learners[0]), dataclasses.asdict(learner)
                differ = sorted(k for k in a if a[k] != b[k])
                raise ConfigError(
                    f"population: members need one learner configuration; seed {t.config.run.seed} differs in "
                    f"learner.{', learner.'.join(differ)}"
                )
        self.trainers = trainers
        self.agents = [t.agent for t in trainers]
        updates = [a.fused for a in self.agents if a.fused is not None]  # every one, checked above
        self.rule, self.keep = updates[0].rule, updates[0].keep
        self.networks = fused.FlatNetworks([(a.q, a.target, a.optimizer) for a in self.agents])
        for k, update in enumerate(updates):
            update.attach(self.networks, k)
        self._masks: np.ndarray | None = None
        self._scratch = fused.Scratch()
        self.batch_size = trainers[0].config.learner.batch_size
        self._batches: dict[int, Batch] = {}  # by member count: the stacked batch's arrays

    @property
    def size(self) -> int:
        return len(self.agents)

    def _dropout(self, members: list[int], rows: int) -> np.ndarray | None:
        if self.keep >= 1.0:
            return None
        shape = (len(members), rows, self.networks.layout.shapes[2][0])
        if self._masks is None or self._masks.shape != shape:
            self._masks = np.empty(shape, dtype=np.float32)
        return dropout_masks([self.agents[k].dropout_generator for k in members], self._masks, self.keep)

    def _batch(self, n: int) -> Batch:
        """The stacked batch of n members (obs, action, reward, next_obs, done), allocated once per n."""
        if n not in self._batches:
            b, d = self.batch_size, self.networks.layout.shapes[0][1]
            self._batches[n] = (
                np.empty((n, b, d), dtype=np.float32),
                np.empty((n, b), dtype=np.int64),
                np.empty((n, b), dtype=np.float32),
                np.empty((n, b, d), dtype=np.float32),
                np.empty((n, b), dtype=np.float32),
            )
        return self._batches[n]

    def update(self, members: list[int], replays: list[ReplayBuffer]) -> list[float]:
        """One TD step of each listed member on a batch from its replay memory, as one computation; their
        losses."""
        nets = self.networks
        every = len(members) == self.size
        pick = slice(None) if every else np.asarray(members)
        q, target, square = (a if every else a[pick] for a in (nets.q, nets.target, nets.square))
        batch = self._batch(len(members))
        for row, replay in enumerate(replays):
            obs, action, reward, next_obs, done = batch
            replay.sample(self.batch_size, (obs[row], action[row], reward[row], next_obs[row], done[row]))
        online = np.array([self.agents[k].bootstraps_online for k in members])
        mask = self._dropout(members, self.batch_size)
        losses = fused.td_update(self.rule, nets.layout, q, target, square, batch, mask, online, self._scratch)
        if not every:  # fancy indexing copied the rows out
            nets.q[pick], nets.square[pick] = q, square
        nets.steps[pick] += 1
        for k in members:
            self.agents[k].count_update()
        return losses.tolist()


class Handoff(Protocol):
    """How a population hears that it should hand members on, and says which it handed (tb_bringup.sweep's
    FileHandoff)."""

    def asked(self) -> bool:
        """Whether a handoff was asked since the last look (each ask answered once)."""
        ...

    def handed(self, members: list[int]) -> None:
        """These members (indices into the population's runs; none: nothing worth handing) are stopped and
        checkpointed with their replay memories."""
        ...


class _Member:
    """One run's episodes, stepped to each update in turn."""

    def __init__(self, files: RunFiles, on_episode: Callable[[int, EpisodeMetrics], None] | None, index: int):
        self.files, self.on_episode, self.index = files, on_episode, index
        self.steps: EpisodeSteps | None = None
        self.began = 0.0
        self.leaving = False  # handed on: stops at its next episode end

    @property
    def episodes_left(self) -> int:
        trainer = self.files.trainer
        return trainer.config.run.episodes - trainer.episode

    def next_update(self, loss: float | None) -> ReplayBuffer | None:
        """Play on to the next update (answering the last one with `loss`): the replay memory to sample; None once
        the run is done or stopped."""
        trainer = self.files.trainer
        while True:
            if self.steps is None:
                if self.files.finished or trainer.stop_requested or trainer.pause_requested or self.leaving:
                    return None
                self.steps, self.began, loss = trainer.episode_steps(), time.monotonic(), None
            try:
                return self.steps.send(loss)  # type: ignore[arg-type]  # None starts the generator
            except StopIteration as end:
                self.steps = None
                if end.value is None:  # stopped mid-episode: dropped, as a run alone drops it
                    return None
                self.files.record(end.value, time.monotonic() - self.began)
                if self.on_episode:
                    self.on_episode(self.index, end.value)


def choose_leavers(members: list[_Member], live: list[int], min_left: int) -> list[int]:
    """Half of the live members, those with the most episodes left and at least min_left of them."""
    able = sorted((k for k in live if members[k].episodes_left >= min_left), key=lambda k: -members[k].episodes_left)
    return sorted(able[: len(live) // 2])


def train_population(
    runs: list[RunFiles],
    on_episode: Callable[[int, EpisodeMetrics], None] | None = None,
    handoff: Handoff | None = None,
    min_left: int = HANDOFF_MIN_EPISODES,
) -> list[list[EpisodeMetrics]]:
    """Train every run to its config.run.episodes as one population; each run's folder ends as a run alone would
    leave it, or, for a member handed on (handoff), as a run stopped at an episode end with its replay memory in
    its checkpoint. on_episode(member index, metrics) after each member's episode."""
    check_memory([r.trainer.config for r in runs])
    for r in runs:
        r.open()
    population = Population([r.trainer for r in runs])
    ended = looked = 0  # member episodes: a handoff is looked for at each episode end, where members can leave

    def episode_ended(k: int, m: EpisodeMetrics) -> None:
        nonlocal ended
        ended += 1
        if on_episode:
            on_episode(k, m)

    members = [_Member(r, episode_ended, k) for k, r in enumerate(runs)]
    losses: dict[int, float | None] = dict.fromkeys(range(len(members)))
    live = list(range(len(members)))
    leaving: list[int] = []
    closed: set[int] = set()
    try:
        while live:
            if handoff is not None and not leaving and ended > looked:
                looked = ended
                if handoff.asked():
                    leaving = choose_leavers(members, live, min_left)
                    for k in leaving:
                        members[k].leaving = True
                    if not leaving:
                        handoff.handed([])
            asked = [(k, members[k].next_update(losses[k])) for k in live]
            requests = [(k, b) for k, b in asked if b is not None]
            live = [k for k, _ in requests]
            for k, b in asked:
                if b is None and members[k].leaving and k not in closed:
                    runs[k].close(with_replay=True)  # resumed elsewhere exactly where it stopped
                    closed.add(k)
            if leaving and closed.issuperset(leaving):
                assert handoff is not None
                handoff.handed(leaving)
                leaving = []
            if requests:
                answered = population.update(live, [b for _, b in requests])
                losses = dict(zip(live, answered, strict=True))
    finally:
        for r in runs:
            r.close_scalars()
    for k, r in enumerate(runs):
        if k not in closed:
            r.close()
    return [r.trainer.metrics for r in runs]
