"""TensorBoard scalars beside metrics.csv: one point per episode, read back with TensorBoard's own reader."""

import math

import numpy as np
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator
from torch.utils.tensorboard import SummaryWriter

from tb_dql_agent.trainer import train


def scalars(path):
    acc = EventAccumulator(str(path))
    acc.Reload()
    return {tag: [(e.step, e.value) for e in acc.Scalars(tag)] for tag in acc.Tags()["scalars"]}


def test_every_episode_is_one_point_of_each_scalar(make_trainer, tmp_path):
    metrics = train(make_trainer(), tmp_path)
    logged = scalars(tmp_path)
    for tag in ("charts/epsilon", "charts/goals", "charts/goal_rate", "charts/violations", "charts/collision",
                "charts/steps_per_second", "assist/takeovers"):  # fmt: skip
        assert [s for s, _ in logged[tag]] == [m.episode for m in metrics], tag
    # no point for an episode without an update (the first 64 steps fill the replay memory), rather than a NaN
    assert [s for s, _ in logged["losses/td_loss"]] == [m.episode for m in metrics if not math.isnan(m.loss)]
    assert math.isnan(metrics[0].loss)
    assert [v for _, v in logged["charts/epsilon"]] == [float(np.float32(m.epsilon)) for m in metrics]
    assert [v for _, v in logged["charts/collision"]] == [float(m.collision) for m in metrics]
    assert all(v > 0 for _, v in logged["charts/steps_per_second"])


def test_a_resumed_run_drops_what_a_killed_run_wrote_after_its_checkpoint(make_trainer, tmp_path):
    train(make_trainer(run={"episodes": 3}), tmp_path)
    late = SummaryWriter(str(tmp_path))  # a run killed after episode 5, its last checkpoint at 3
    for episode in (4, 5):
        late.add_scalar("charts/epsilon", -1.0, episode)
    late.close()
    metrics = train(make_trainer(), tmp_path, resume=True)
    logged = scalars(tmp_path)["charts/epsilon"]
    assert [s for s, _ in logged] == [1, 2, 3, 4, 5, 6]
    assert [v for _, v in logged] == [float(np.float32(m.epsilon)) for m in metrics]


def test_max_q_is_the_mean_over_greedy_steps(make_trainer, tmp_path):
    trainer = make_trainer()
    random = trainer.run_episode(epsilon=1.0)
    greedy = trainer.run_episode(epsilon=0.0)
    assert math.isnan(random.mean_max_q)
    assert math.isfinite(greedy.mean_max_q)
    metrics = train(make_trainer(exploration={"epsilon_start": 0.0, "epsilon_min": 0.0}), tmp_path)
    logged = dict(scalars(tmp_path)["losses/mean_max_q"])
    assert logged.keys() == {m.episode for m in metrics}
    assert all(math.isclose(logged[m.episode], m.mean_max_q, rel_tol=1e-6) for m in metrics)


def test_no_event_file_when_switched_off(make_trainer, tmp_path):
    train(make_trainer(run={"tensorboard": False, "episodes": 2}), tmp_path)
    assert not list(tmp_path.glob("events.out.tfevents.*"))
