import csv
import dataclasses

import numpy as np
import pytest
import torch
from bringup_helpers import small_config

from tb_bringup.train import main as train_main
from tb_common.config import ConfigError
from tb_dql_agent import checkpoint as ckpt_module
from tb_dql_agent.checkpoint import CheckpointError, load_checkpoint
from tb_dql_agent.config import default_config_path, load_config
from tb_dql_agent.env import EpisodeInterruptedError
from tb_dql_agent.trainer import train


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_training_runs_and_counts(make_trainer, tmp_path):
    trainer = make_trainer()
    metrics = train(trainer, tmp_path)
    assert [m.episode for m in metrics] == list(range(1, 7))
    assert metrics[-1].env_steps == sum(m.steps for m in metrics)
    assert all(m.collision or m.timeout for m in metrics)
    assert trainer.agent.updates == metrics[-1].env_steps - 63  # one update per step once 64 are stored
    assert len(rows(tmp_path / "metrics.csv")) == 6


@pytest.mark.parametrize("seed", [1, 2])  # seed 2's next goal depends on the last one's (goal_min_separation)
def test_stop_and_resume_equals_uninterrupted_run(make_trainer, tmp_path, seed):
    straight = tmp_path / "straight"
    train(make_trainer(run={"seed": seed}), straight)
    split = tmp_path / "split"
    train(make_trainer(run={"episodes": 3, "seed": seed}), split)
    resumed = make_trainer(run={"seed": seed})
    train(resumed, split, resume=True)
    assert rows(split / "metrics.csv") == rows(straight / "metrics.csv")
    a, b = load_checkpoint(split / "checkpoint.pt"), load_checkpoint(straight / "checkpoint.pt")
    for name, tensor in a["agent"]["q"].items():
        assert torch.equal(tensor, b["agent"]["q"][name]), name


def test_init_from_starts_with_the_other_runs_networks_and_fresh_counters(make_trainer, tmp_path):
    source = tmp_path / "sim"
    train(make_trainer(run={"episodes": 3}), source)
    saved = load_checkpoint(source / "checkpoint.pt")
    warm = make_trainer(run={"episodes": 1})
    captured = {}
    original = warm.run_episode

    def first_episode(*args, **kwargs):  # the weights as the first episode begins
        captured.setdefault("q", {k: v.clone() for k, v in warm.agent.state_dict()["q"].items()})
        return original(*args, **kwargs)

    warm.run_episode = first_episode
    metrics = train(warm, tmp_path / "robot", init_from=source / "checkpoint.pt")
    for name, tensor in saved["agent"]["q"].items():
        assert torch.equal(captured["q"][name], tensor), name
    assert [m.episode for m in metrics] == [1]
    assert metrics[0].epsilon == 1.0  # this run's exploration, not the source's decayed one
    # A mismatched source is a clear error and nothing is written.
    with pytest.raises(CheckpointError, match="bogus.pt"):
        train(make_trainer(), tmp_path / "none", init_from=tmp_path / "bogus.pt")
    assert not (tmp_path / "none" / "checkpoint.pt").exists()


def test_stop_request_drops_only_the_unfinished_episode(make_trainer, tmp_path):
    trainer = make_trainer()
    original = trainer.env.step
    calls = {"n": 0}

    def step(action):
        calls["n"] += 1
        if calls["n"] == 150:
            trainer.stop_requested = True
        return original(action)

    trainer.env.step = step
    metrics = train(trainer, tmp_path)
    assert 0 < len(metrics) < 6
    saved = load_checkpoint(tmp_path / "checkpoint.pt")
    assert len(saved["metrics"]) == len(metrics) == len(rows(tmp_path / "metrics.csv"))


def test_a_run_stopped_before_its_first_episode_checkpoints_its_empty_replay_memory(make_trainer, tmp_path):
    trainer = make_trainer()  # save_replay, with no transition stored yet: arrays of 0 or 1 rows
    trainer.stop_requested = True
    assert train(trainer, tmp_path) == []
    resumed = make_trainer()
    resumed.load_state_dict(load_checkpoint(tmp_path / "checkpoint.pt"), "checkpoint.pt", resume=True)
    assert resumed.replay.state_dict()["meta"] == trainer.replay.state_dict()["meta"] and resumed.episode == 0


def test_interrupted_write_keeps_the_previous_checkpoint(make_trainer, tmp_path, monkeypatch):
    trainer = make_trainer(run={"episodes": 3})
    train(trainer, tmp_path)
    good = load_checkpoint(tmp_path / "checkpoint.pt")

    def dying_save(obj, f):
        f.write(b"PK\x03\x04 half a checkpoint")
        raise KeyboardInterrupt  # killed mid-write

    monkeypatch.setattr(ckpt_module.torch, "save", dying_save)
    with pytest.raises(KeyboardInterrupt):
        ckpt_module.save_checkpoint({"x": 1}, tmp_path / "checkpoint.pt")
    assert len(load_checkpoint(tmp_path / "checkpoint.pt")["metrics"]) == len(good["metrics"])
    assert not list(tmp_path.glob(".checkpoint.pt.*"))

    def full_disk(obj, f):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(ckpt_module.torch, "save", full_disk)
    with pytest.raises(CheckpointError, match="No space left on device; previous one kept"):
        ckpt_module.save_checkpoint({"x": 1}, tmp_path / "checkpoint.pt")
    assert load_checkpoint(tmp_path / "checkpoint.pt")["format"] == ckpt_module.FORMAT


def test_kill_9_during_saves_leaves_a_loadable_checkpoint(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    path = tmp_path / "checkpoint.pt"
    writer = (
        "import sys, torch\n"
        "from tb_dql_agent.checkpoint import save_checkpoint\n"
        "i = 0\n"
        "while True:\n"
        "    save_checkpoint({'i': i, 'blob': torch.full((4_000_000,), float(i))}, sys.argv[1])\n"
        "    print(i, flush=True)\n"
        "    i += 1\n"
    )
    for delay in (0.0, 0.013, 0.029, 0.047, 0.071):
        proc = subprocess.Popen([sys.executable, "-c", writer, str(path)], stdout=subprocess.PIPE, text=True)
        proc.stdout.readline()  # one checkpoint is complete; the next saves are in progress
        time.sleep(delay)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        state = load_checkpoint(path)  # the checksum passes: a whole checkpoint, never a mix
        assert torch.equal(state["blob"], torch.full((4_000_000,), float(state["i"])))
    ckpt_module.save_checkpoint({"i": -1}, path)
    assert not list(tmp_path.glob(".checkpoint.pt.*")), "killed writers' temporary files were not cleared"


def test_corrupt_and_mismatched_checkpoints(make_trainer, tmp_path):
    path = tmp_path / "checkpoint.pt"
    train(make_trainer(run={"episodes": 2}), tmp_path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(CheckpointError, match="not a readable checkpoint"):
        load_checkpoint(path)
    torch.save({"weights": torch.zeros(2)}, path)
    with pytest.raises(CheckpointError, match="expected checkpoint format"):
        load_checkpoint(path)
    train(make_trainer(run={"episodes": 2}), tmp_path / "b")
    other = make_trainer(learner={"hidden": 32})
    with pytest.raises(CheckpointError, match=r"different learner settings: \['hidden'\]"):
        other.load_state_dict(load_checkpoint(tmp_path / "b" / "checkpoint.pt"), "b", resume=True)


def test_evaluation_cli_is_greedy_and_does_not_learn(make_trainer, tmp_path, capsys):
    train(make_trainer(run={"episodes": 2}), tmp_path / "run")
    code = train_main(
        [
            "--out",
            str(tmp_path / "eval"),
            "--evaluate",
            str(tmp_path / "run" / "checkpoint.pt"),
            "--episodes",
            "2",
            "--quiet",
            "--seed",
            "1",
        ]
    )
    assert code == 0
    evals = rows(tmp_path / "eval" / "eval.csv")
    assert len(evals) == 2 and {r["epsilon"] for r in evals} == {"0.0"} and {r["decision"] for r in evals} == {"eval"}


@pytest.mark.parametrize(
    "overrides,message",
    [
        ({"exploration": {"method": "greedy"}}, r"exploration.method': expected one of"),
        ({"learner": {"batchsize": 3}}, r"unknown field\(s\) \['learner.batchsize'\]"),
        ({"learner": {"batch_size": 64, "replay_capacity": 10}}, "exceeds learner.replay_capacity"),
        ({"exploration": {"epsilon_start": 1.5}}, r"exploration.epsilon_start': expected in \[0, 1\]"),
        ({"learner": {"gamma": "high"}}, r"learner.gamma': expected a finite number"),
    ],
)
def test_bad_config_is_one_clear_error(overrides, message):
    with pytest.raises(ConfigError, match=message):
        load_config(default_config_path(), overrides)


def test_cli_reports_bad_config(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("learner: {optimiser: sgd}\n")
    assert train_main(["--config", str(bad), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    assert "learner.optimiser" in capsys.readouterr().err


def test_small_config_helper_matches_file():
    assert small_config().learner.batch_size == 64


def relabel_as_assisted(trainer, commands):
    """Report the env's step k (1-based) in `commands` as driven by the DWA with the executed (v, w) commands[k]."""
    original, calls = trainer.env.step, {"n": 0}

    def step(action):
        calls["n"] += 1
        result = original(action)
        if calls["n"] in commands:
            return dataclasses.replace(result, assisted=True, executed=commands[calls["n"]])
        return result

    trainer.env.step = step


def record_calls(obj, name, keep):
    """Wrap obj.name so that each call appends keep(args, result) to the returned list."""
    original, log = getattr(obj, name), []

    def wrapper(*args):
        result = original(*args)
        log.append(keep(args, result))
        return result

    setattr(obj, name, wrapper)
    return log


# An arc 0.011 m/s slow and 0.05 rad/s right of the slow right turn (action index 3), a reverse, a turn in place,
# a stop: only the arc is one of the DQN's actions.
ASSISTED = {3: (0.139, -0.8), 4: (-0.05, 0.0), 5: (0.0, 1.0), 6: None}


@pytest.mark.parametrize("mode", ["executed", "skip", "dqn"])
def test_assisted_transitions_pair_the_credited_action_with_its_reward(make_trainer, mode):
    trainer = make_trainer(run={"episodes": 1}, learner={"assisted_replay": mode})
    relabel_as_assisted(trainer, ASSISTED)
    chosen = record_calls(trainer.agent, "act", lambda args, action: action)
    scored = record_calls(trainer.task, "step", lambda args, out: (args[0], out[1].reward))
    stored = record_calls(trainer.replay, "add", lambda args, _: (args[1], args[2]))
    m = trainer.run_episode()
    assert m.steps > 6 and len(scored) == m.steps
    credited = {"executed": [3, None, None, None], "skip": [None] * 4, "dqn": chosen[2:6]}[mode]
    assert [a for a, _ in scored[:6]] == chosen[:2] + credited
    assert [a for a, _ in scored[6:]] == chosen[6:]  # the DQN drove again
    # Replay holds exactly the credited steps, each with the reward scored for its action.
    assert stored == [s for s in scored if s[0] is not None]


@pytest.mark.parametrize("penalty", [0.0, 30.0])
def test_the_dqn_step_the_dwa_took_over_after_pays_the_takeover_penalty(make_trainer, penalty):
    trainer = make_trainer(run={"episodes": 1}, learner={"takeover_penalty": penalty})
    # The DWA takes over at steps 3 (to 4) and 8, with arcs the learner credits to the slow right turn.
    relabel_as_assisted(trainer, {k: (0.139, -0.8) for k in (3, 4, 8)})
    scored = record_calls(trainer.task, "step", lambda args, out: out[1].reward)
    stored = record_calls(trainer.replay, "add", lambda args, _: args[2])
    m = trainer.run_episode()
    assert m.steps > 8 and m.takeovers == 2
    # Every step is stored once, in order; only steps 2 and 7, after which the DWA took over, pay.
    expected = [r - (penalty if k in (2, 7) else 0.0) for k, r in enumerate(scored, start=1)]
    assert stored == pytest.approx(expected)
    assert m.episode_return == pytest.approx(sum(expected))


@pytest.mark.parametrize("penalty", [0.0, 30.0])
def test_with_takeover_terminal_the_step_into_a_takeover_is_stored_as_a_collision_and_the_episode_goes_on(
    make_trainer, penalty
):
    trainer = make_trainer(
        run={"episodes": 1}, learner={"takeover_terminal": True, "takeover_penalty": penalty}, task={"max_steps": 30}
    )
    relabel_as_assisted(trainer, {k: (0.139, -0.8) for k in (3, 4, 8)})
    scored = record_calls(trainer.task, "step", lambda args, out: (out[1].reward, out[1].collision))
    stored = record_calls(trainer.replay, "add", lambda args, _: (args[2], args[4]))
    m = trainer.run_episode()
    assert m.steps > 8 and m.takeovers == 2
    collision = trainer.config.task.reward_collision - penalty
    # steps 2 and 7 (after which the DWA took over) are terminal collisions; every other step is stored as scored
    expected = [(collision, True) if k in (2, 7) else s for k, s in enumerate(scored, start=1)]
    assert stored == pytest.approx(expected)
    assert not any(c for _, c in scored[:8])  # they were no collisions of the episode, which went on after them
    assert m.episode_return == pytest.approx(sum(r for r, _ in expected))


def stored_transitions(replay) -> list[tuple]:
    """Every valid transition as the replay memory holds it: (obs, action, reward, next_obs, done), slot order."""
    slots = [k for k in range(replay.filled) if replay.valid[k]]
    return [
        (
            replay.obs[k].tobytes(),
            int(replay.action[k]),
            float(replay.reward[k]),
            replay.obs[replay.next_slot[k]].tobytes(),
            bool(replay.done[k]),
        )
        for k in slots
    ]


@pytest.mark.parametrize("terminal", [False, True])
@pytest.mark.parametrize("mode", ["proposed", "all"])
def test_blocked_actions_on_dwa_steps_are_stored_as_collisions_and_the_replay_chain_stays_whole(
    make_trainer, mode, terminal
):
    trainer = make_trainer(
        run={"episodes": 1},
        task={"max_steps": 12},
        learner={"blocked_actions": mode, "takeover_terminal": terminal, "learning_starts": 100_000},
    )
    relabel_as_assisted(trainer, {k: (0.139, -0.8) for k in (3, 4, 8)})
    # the shield sees every action collide on the scan of step 3's start and actions 0 and 1 on step 8's
    looks = iter([np.ones(5, bool), np.zeros(5, bool), np.array([1, 1, 0, 0, 0], bool)])
    trainer.shield.collides = lambda ranges, distance=None: next(looks)
    chosen = record_calls(trainer.agent, "act", lambda args, action: (args[0].tobytes(), action))
    added = record_calls(
        trainer.replay,
        "add",
        lambda args, _: (
            np.asarray(args[0], np.float32).tobytes(),
            int(args[1]),
            float(np.float32(args[2])),
            np.asarray(args[3], np.float32).tobytes(),
            bool(args[4]),
        ),
    )
    trainer.run_episode()
    collision = trainer.config.task.reward_collision
    labels = [a for a in added if a[0] == a[3] and a[2] == collision and a[4]]
    obs3, proposed3 = chosen[2]
    obs8, proposed8 = chosen[7]
    want = {
        "all": [(obs3, k) for k in range(5)] + [(obs8, 0), (obs8, 1)],
        "proposed": [(obs3, proposed3)] + ([(obs8, proposed8)] if proposed8 in (0, 1) else []),
    }[mode]
    assert [(a[0], a[1]) for a in labels] == want
    # the memory holds exactly what was added, each transition with its own observations
    assert sorted(stored_transitions(trainer.replay)) == sorted(added)


def test_with_a_blocked_distance_the_dqns_own_steps_label_the_actions_the_dwa_would_have_taken_over_after(
    make_trainer,
):
    trainer = make_trainer(
        run={"episodes": 1},
        task={"max_steps": 6},
        learner={"blocked_actions": "all", "blocked_distance": 0.17, "learning_starts": 100_000},
    )
    relabel_as_assisted(trainer, {3: (0.139, -0.8)})
    asked = []

    def collides(ranges, distance=None):
        asked.append(distance)
        return np.array([1, 0, 0, 0, 0], bool)  # the fast left turn, always

    trainer.shield.collides = collides
    stored = record_calls(trainer.replay, "add", lambda args, _: (int(args[1]), float(args[2]), bool(args[4])))
    m = trainer.run_episode()
    # the DQN's steps look at the takeover distance, the DWA's (step 3) at the collision distance
    assert asked == [0.17, 0.17, None] + [0.17] * (m.steps - 3)
    labels = [s for s in stored if s == (0, trainer.config.task.reward_collision, True)]
    assert len(labels) >= m.steps  # one per step (and the DQN's own, if it took action 0 into a collision)


def test_a_step_budget_ends_training_at_the_episode_where_the_steps_reach_it(make_trainer, tmp_path):
    whole = train(make_trainer(run={"episodes": 6}), tmp_path / "whole")
    budget = whole[1].env_steps + 1  # reached during episode 3
    metrics = train(make_trainer(run={"episodes": 6, "step_budget": budget}), tmp_path / "budget")
    assert [m.episode for m in metrics] == [1, 2, 3]
    assert metrics[-1].env_steps >= budget > metrics[-2].env_steps
    assert rows(tmp_path / "budget" / "metrics.csv") == rows(tmp_path / "whole" / "metrics.csv")[:3]


def test_a_negative_takeover_penalty_is_a_clear_error():
    with pytest.raises(ConfigError, match=r"learner.takeover_penalty': expected >= 0"):
        load_config(default_config_path(), {"learner": {"takeover_penalty": -1.0}})


def test_takeovers_and_goals_reached_on_assisted_steps_are_counted(make_trainer, tmp_path):
    # A goal tolerance wider than the arena: every step reaches its goal.
    trainer = make_trainer(run={"episodes": 1}, task={"goal_tolerance": 10.0})
    relabel_as_assisted(trainer, {k: (0.1, 0.5) for k in (3, 4, 5, 8)})  # two takeovers: steps 3-5 and step 8
    train(trainer, tmp_path)
    m = trainer.metrics[0]
    assert m.steps > 8 and m.goals == m.steps
    assert (m.assisted_steps, m.takeovers, m.assisted_goals) == (4, 2, 4)
    assert rows(tmp_path / "metrics.csv")[0]["assisted_goals"] == "4"


def _limit_file_size(limit: int):
    def apply() -> None:  # in the child: writes past `limit` bytes fail with EFBIG, as a full disk fails them
        import resource
        import signal

        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return apply


def test_a_refused_checkpoint_write_is_one_error_and_keeps_the_previous_one(tmp_path):
    import subprocess
    import sys

    import yaml

    config = tmp_path / "small.yaml"
    config.write_text(yaml.safe_dump({"learner": {"replay_capacity": 5000}, "task": {"max_steps": 20}}))
    out = tmp_path / "run"
    args = [sys.executable, "-m", "tb_bringup.train", "--config", str(config), "--out", str(out), "--quiet"]
    assert subprocess.run([*args, "--episodes", "1"], capture_output=True).returncode == 0
    before = (out / "checkpoint.pt").read_bytes()
    # The checkpoint is ~300 kB: with files capped at 64 kB its write fails, the metrics CSV's do not.
    run = subprocess.run(
        [*args, "--episodes", "2", "--resume"], capture_output=True, text=True, preexec_fn=_limit_file_size(65536)
    )
    assert run.returncode == 2
    err = run.stderr.strip().splitlines()
    assert len(err) == 1 and "could not write checkpoint" in err[0] and "previous one kept" in err[0], run.stderr
    assert (out / "checkpoint.pt").read_bytes() == before
    assert "File too large" in err[0]  # the system's reason, not the serializer's
    assert len(load_checkpoint(out / "checkpoint.pt")["metrics"]) == 1
    assert not list(out.glob(".checkpoint.pt.*.tmp")), "a partial temporary file was left behind"


def test_a_refused_metrics_write_is_one_error_and_leaves_no_half_row(tmp_path):
    import subprocess
    import sys

    import yaml

    config = tmp_path / "small.yaml"
    config.write_text(yaml.safe_dump({"learner": {"replay_capacity": 5000}, "task": {"max_steps": 20}}))
    out = tmp_path / "run"
    args = [sys.executable, "-m", "tb_bringup.train", "--config", str(config), "--out", str(out), "--quiet"]
    assert subprocess.run([*args, "--episodes", "1"], capture_output=True).returncode == 0
    csv_before, ckpt_before = (out / "metrics.csv").read_bytes(), (out / "checkpoint.pt").read_bytes()
    # room for the rewrite of the CSV at resume, not for the next episode's row (a full disk, as EFBIG)
    limited = _limit_file_size(len(csv_before) + 40)
    run = subprocess.run([*args, "--episodes", "3", "--resume"], capture_output=True, text=True, preexec_fn=limited)
    assert run.returncode == 2
    err = run.stderr.strip().splitlines()
    assert len(err) == 1 and "metrics.csv: could not append episode 2: File too large" in err[0], run.stderr
    assert (out / "metrics.csv").read_bytes() == csv_before, "half a row left in the metrics"
    assert (out / "checkpoint.pt").read_bytes() == ckpt_before
    assert subprocess.run([*args, "--episodes", "3", "--resume"], capture_output=True).returncode == 0
    assert [int(r["episode"]) for r in rows(out / "metrics.csv")] == [1, 2, 3]


class FlakyEnv:
    """The in-process robot with its world restarting under chosen steps (as a simulator respawn does)."""

    def __init__(self, env, interrupt_at_steps):
        self.env, self.beam_angles = env, env.beam_angles
        self.interrupt_at, self.steps = set(interrupt_at_steps), 0

    def reset(self):
        return self.env.reset()

    def step(self, action):
        self.steps += 1
        if self.steps in self.interrupt_at:
            raise EpisodeInterruptedError("/scan went back in time")
        return self.env.step(action)

    def set_goal(self, goal):
        self.env.set_goal(goal)

    def state_dict(self):
        return self.env.state_dict()

    def load_state_dict(self, state):
        self.env.load_state_dict(state)


def test_an_interrupted_episode_is_played_again_under_its_number(make_trainer, tmp_path):
    trainer = make_trainer(run={"episodes": 4})
    trainer.env = FlakyEnv(trainer.env, {70, 75})  # twice inside episode 2
    notes = []
    trainer.on_interrupt = notes.append
    metrics = train(trainer, tmp_path)
    assert [m.episode for m in metrics] == [1, 2, 3, 4]
    assert [int(r["episode"]) for r in rows(tmp_path / "metrics.csv")] == [1, 2, 3, 4]
    assert trainer.interrupted_episodes == 2
    assert len(notes) == 2 and all("episode 2 interrupted" in n for n in notes)
    # the played steps of the interrupted attempts are not counted in any episode
    assert metrics[-1].env_steps == sum(m.steps for m in metrics)


def test_training_gives_up_after_max_interruptions_in_a_row(make_trainer, tmp_path):
    trainer = make_trainer(run={"episodes": 2, "max_interruptions": 3})
    trainer.env = FlakyEnv(trainer.env, range(1, 10_000))
    with pytest.raises(RuntimeError, match="4 attempts at episode 1 interrupted"):
        train(trainer, tmp_path)
    assert rows(tmp_path / "metrics.csv") == []


class HeldEnv(FlakyEnv):
    """The in-process robot with a person holding it for chosen steps: the simulator moves on (a teleop nudge), and
    the step comes back marked held."""

    def __init__(self, env, held_at_steps):
        super().__init__(env, ())
        self.held_at = set(held_at_steps)

    def step(self, action):
        self.steps += 1
        result = self.env.step(2)  # whatever the DQN asked: the person drives straight on
        return dataclasses.replace(result, held=True) if self.steps in self.held_at else result


def test_held_steps_are_neither_learned_nor_counted(make_trainer, tmp_path):
    trainer = make_trainer(run={"episodes": 2})
    trainer.env = HeldEnv(trainer.env, range(5, 15))
    stored = []
    add = trainer.replay.add
    trainer.replay.add = lambda *a, **k: (stored.append(a), add(*a, **k))[1]
    metrics = train(trainer, tmp_path)
    assert metrics[0].held_steps == 10 and metrics[1].held_steps == 0
    assert metrics[-1].env_steps == sum(m.steps for m in metrics) == trainer.env.steps - 10
    assert len(stored) == metrics[-1].env_steps  # one transition per counted step, none for the held ones
    assert [int(r["held_steps"]) for r in rows(tmp_path / "metrics.csv")] == [10, 0]


def test_a_pause_drops_the_episode_in_play_and_train_resumes_where_it_was(make_trainer, tmp_path):
    trainer = make_trainer(run={"episodes": 3})
    original = trainer.env.step
    low = [True]  # once

    def step(action):  # the battery runs low on episode 2's first step
        if trainer.episode == 1 and low:
            low.pop()
            trainer.pause_requested = True
        return original(action)

    trainer.env.step = step
    first = train(trainer, tmp_path)
    assert [m.episode for m in first] == [1]
    assert load_checkpoint(tmp_path / "checkpoint.pt")["counters"][2] == first[0].env_steps
    trainer.pause_requested = False
    metrics = train(trainer, tmp_path)
    assert [m.episode for m in metrics] == [1, 2, 3]
    assert [int(r["episode"]) for r in rows(tmp_path / "metrics.csv")] == [1, 2, 3]


def test_a_trainer_runs_numpys_blas_on_one_thread_whatever_the_environment_asked(make_trainer):
    """OpenBLAS on two threads rounds the update's products differently, so a run's numbers would depend on the
    machine's cores and on OPENBLAS_NUM_THREADS: every trainer (in-process, population member, agent node) pins
    one thread."""
    from threadpoolctl import threadpool_info, threadpool_limits

    def blas_threads() -> set[int]:
        return {i["num_threads"] for i in threadpool_info() if i["internal_api"] == "openblas"}

    threadpool_limits(2, user_api="blas")
    assert blas_threads() == {2}  # what a two-core machine without the variable starts with
    make_trainer()
    assert blas_threads() == {1}
