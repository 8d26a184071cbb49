"""Population training (tb_dql_agent.population): K runs in one process with their updates batched, each run's
files as it would write them alone."""

import copy
import dataclasses
import filecmp

import numpy as np
import pytest
import torch

from tb_common.config import ConfigError
from tb_dql_agent.checkpoint import load_checkpoint
from tb_dql_agent.population import Population, check_memory, replay_bytes, train_population
from tb_dql_agent.trainer import RunFiles, train

FILES = ("metrics.csv", "greedy.csv")


def fill(trainer, n=300):
    """Random transitions in the trainer's replay memory."""
    rng = np.random.default_rng(trainer.config.run.seed)
    dim = trainer.task.obs_dim
    for _ in range(n):
        obs, nxt = rng.random(dim, dtype=np.float32), rng.random(dim, dtype=np.float32)
        trainer.replay.add(obs, int(rng.integers(5)), float(rng.normal()), nxt, bool(rng.random() < 0.1), False)


def weights(agent):
    return {k: v.clone() for k, v in agent.q.state_dict().items()}


@pytest.mark.parametrize(
    "learner",
    [
        {},
        {"robotis": True, "target_update": 4},
        {"loss": "huber", "double_dqn": True},
        {"dropout": 0.0},
        {"products": "numpy"},
        {"products": "torch"},
        {"products": "torch", "robotis": True, "target_update": 4},
    ],
)
def test_a_members_update_is_the_run_alones_update_on_the_same_batch(make_trainer, learner):
    trainers = [make_trainer(run={"seed": s}, learner=learner) for s in (1, 2, 3)]
    for t in trainers:
        fill(t)
    alone = copy.deepcopy(trainers)  # the same networks, replay memories and random streams
    for b in alone:
        b.agent.fused.refresh()  # a deep copy loses the tensors' sharing of the flat arrays: bind the copies anew
    population = Population(trainers)
    for step in range(6):
        # all members, then a subset (a member between episodes or finished)
        members = [0, 1, 2] if step % 2 == 0 else [0, 2]
        losses = population.update(members, [trainers[k].replay for k in members])
        for k, loss in zip(members, losses, strict=True):
            b = alone[k]
            assert loss == b.agent.update(*b.replay.sample(b.config.learner.batch_size))
    for t, b in zip(trainers, alone, strict=True):
        assert t.agent.updates == b.agent.updates
        for name, tensor in weights(b.agent).items():
            # either stacked product runs each member's BLAS product as the run alone does: equal, not only close
            assert torch.equal(weights(t.agent)[name], tensor), name
        for name, tensor in b.agent.target.state_dict().items():
            assert torch.equal(t.agent.target.state_dict()[name], tensor), name
        sa, sb = t.agent.optimizer.state_dict()["state"], b.agent.optimizer.state_dict()["state"]
        for i in sb:
            assert float(sa[i]["step"]) == float(sb[i]["step"])
            assert torch.equal(sa[i]["square_avg"], sb[i]["square_avg"])


def population_run(make_trainer, out, seeds=(1, 2, 3), resume=False, run=None, learner=None):
    files = [
        RunFiles(make_trainer(run={"seed": s, **(run or {})}, learner=learner or {}), out / f"s{s}", resume=resume)
        for s in seeds
    ]
    train_population(files)
    return files


def same_files(a, b):
    return all(filecmp.cmp(a / name, b / name, shallow=False) for name in ("metrics.csv",))


def same_networks(a, b):
    qa, qb = load_checkpoint(a / "checkpoint.pt")["agent"], load_checkpoint(b / "checkpoint.pt")["agent"]
    return all(torch.equal(qa["q"][k], qb["q"][k]) for k in qb["q"]) and qa["updates"] == qb["updates"]


@pytest.mark.parametrize("products", ["openblas-haswell", "numpy", "torch"])
def test_a_population_writes_what_its_runs_alone_write_and_reruns_bit_identical(make_trainer, tmp_path, products):
    learner = {"products": products}
    population_run(make_trainer, tmp_path / "a", learner=learner)
    population_run(make_trainer, tmp_path / "b", learner=learner)
    for s in (1, 2, 3):
        train(make_trainer(run={"seed": s}, learner=learner), tmp_path / "alone" / f"s{s}")
        a, b, alone = tmp_path / "a" / f"s{s}", tmp_path / "b" / f"s{s}", tmp_path / "alone" / f"s{s}"
        assert same_files(a, b) and same_networks(a, b)
        assert same_files(a, alone) and same_networks(a, alone)
        assert len((a / "metrics.csv").read_text().splitlines()) == 7  # header and 6 episodes
        assert list(a.glob("events.out.tfevents.*"))  # TensorBoard beside metrics.csv, as a run alone


def test_members_are_independent(make_trainer, tmp_path):
    population_run(make_trainer, tmp_path / "a", seeds=(1, 2, 3))
    population_run(make_trainer, tmp_path / "b", seeds=(1, 7, 3))
    for s in (1, 3):
        assert same_files(tmp_path / "a" / f"s{s}", tmp_path / "b" / f"s{s}")
        assert same_networks(tmp_path / "a" / f"s{s}", tmp_path / "b" / f"s{s}")
    assert not same_files(tmp_path / "a" / "s2", tmp_path / "b" / "s7")


def test_members_of_other_methods_and_episode_counts_train_together(make_trainer, tmp_path):
    """Members need one learner only: methods differ, and a member that finishes first leaves the others alone."""
    files = [
        RunFiles(make_trainer(run={"seed": 1, "episodes": 2}, exploration={"method": "static"}), tmp_path / "p" / "a"),
        RunFiles(make_trainer(run={"seed": 2}, exploration={"method": "scenario"}), tmp_path / "p" / "b"),
    ]
    train_population(files)
    train(make_trainer(run={"seed": 2}, exploration={"method": "scenario"}), tmp_path / "alone")
    assert [m.episode for m in files[0].trainer.metrics] == [1, 2]
    assert same_files(tmp_path / "p" / "b", tmp_path / "alone")


def test_a_resumed_population_equals_an_uninterrupted_one(make_trainer, tmp_path):
    population_run(make_trainer, tmp_path / "straight")
    population_run(make_trainer, tmp_path / "split", run={"episodes": 3})
    population_run(make_trainer, tmp_path / "split", resume=True)
    for s in (1, 2, 3):
        assert same_files(tmp_path / "split" / f"s{s}", tmp_path / "straight" / f"s{s}")
        assert same_networks(tmp_path / "split" / f"s{s}", tmp_path / "straight" / f"s{s}")


class AskOnce:
    """A handoff asked at the population's first look; what it handed, answer by answer."""

    def __init__(self) -> None:
        self.pending, self.answers = True, []

    def asked(self) -> bool:
        asked, self.pending = self.pending, False
        return asked

    def handed(self, members: list[int]) -> None:
        self.answers.append(members)


def test_members_handed_on_go_on_elsewhere_as_if_uninterrupted(make_trainer, tmp_path):
    run = {"save_replay": False}  # the handoff's checkpoint holds the replay memory whatever the config says
    handoff = AskOnce()
    seeds = (1, 2, 3)
    files = [RunFiles(make_trainer(run={"seed": s, **run}), tmp_path / "p" / f"s{s}") for s in seeds]
    train_population(files, handoff=handoff, min_left=1)
    assert handoff.answers == [[0]]  # half of 3 live members, the first of those with the most left
    handed = tmp_path / "p" / "s1"
    state = load_checkpoint(handed / "checkpoint.pt")
    assert 0 < len(state["metrics"]) < 6 and len(state["replay"]["obs"]) > 0  # stopped at an episode end
    assert len((tmp_path / "p" / "s2" / "metrics.csv").read_text().splitlines()) == 7
    train_population([RunFiles(make_trainer(run={"seed": 1, **run}), handed, resume=True)])  # another process's part
    for s in seeds:
        train(make_trainer(run={"seed": s, **run}), tmp_path / "alone" / f"s{s}")
        assert same_files(tmp_path / "p" / f"s{s}", tmp_path / "alone" / f"s{s}")
        assert same_networks(tmp_path / "p" / f"s{s}", tmp_path / "alone" / f"s{s}")


def test_members_with_too_little_left_are_not_handed_on(make_trainer, tmp_path):
    handoff = AskOnce()
    files = [RunFiles(make_trainer(run={"seed": s}), tmp_path / f"s{s}") for s in (1, 2)]
    train_population(files, handoff=handoff, min_left=7)  # 6 episodes each
    assert handoff.answers == [[]]
    assert all(len(f.trainer.metrics) == 6 for f in files)


def test_a_stop_request_checkpoints_every_member(make_trainer, tmp_path):
    files = [RunFiles(make_trainer(run={"seed": s}), tmp_path / f"s{s}") for s in (1, 2)]

    def stop_after_two(index, m):
        if m.episode == 2:
            files[index].trainer.stop_requested = True

    train_population(files, on_episode=stop_after_two)
    for s in (1, 2):
        assert len(load_checkpoint(tmp_path / f"s{s}" / "checkpoint.pt")["metrics"]) == 2


def test_bad_populations_are_refused_with_one_line(make_trainer):
    with pytest.raises(ConfigError, match="expected at least 1 member, got 0"):
        Population([])
    with pytest.raises(ConfigError, match=r"seed 2 differs in learner\.learning_rate"):
        Population([make_trainer(), make_trainer(run={"seed": 2}, learner={"learning_rate": 1e-3})])
    with pytest.raises(ConfigError, match="no batched update"):
        Population([make_trainer(learner={"dueling": True})])
    with pytest.raises(ConfigError, match="does not learn"):
        Population([make_trainer(learn=False)])


def test_replay_memory_is_estimated_before_anything_is_allocated(make_trainer):
    config = make_trainer().config
    slots, per_slot = replay_bytes(config)
    assert slots == min(config.learner.replay_capacity, config.run.episodes * (config.task.max_steps + 1))
    assert per_slot == (config.task.beams + 4) * 4 + 25
    big = dataclasses.replace(
        config,
        learner=dataclasses.replace(config.learner, replay_capacity=1_000_000),
        run=dataclasses.replace(config.run, episodes=818),
        task=dataclasses.replace(config.task, max_steps=500),
    )
    assert check_memory([big] * 15, available=24 * 2**30) == 15 * 818 * 501 * 1481  # Fig. 4's 15 runs fit
    with pytest.raises(ConfigError, match=r"15 runs need up to 8\.5 GiB of replay memory .* 4\.0 GiB available"):
        check_memory([big] * 15, available=4 * 2**30)
