import csv
import math

import numpy as np
import pytest

from tb_bringup.results import episodes_until, main, mean_ci, read_metrics, summary_table
from tb_dql_agent.metrics import FIELDS


def write_run(path, method, seed, goal_rates, violations):
    path.mkdir(parents=True)
    with open(path / "metrics.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        for i, (g, v) in enumerate(zip(goal_rates, violations, strict=True)):
            w.writerow(
                dict.fromkeys(FIELDS, 0)
                | {
                    "episode": i + 1,
                    "goal_rate": g,
                    "violations": v,
                    "total_goals": i,
                    "epsilon": 0.5,
                    "method": method,
                    "seed": seed,
                    "collision": True,
                    "timeout": False,
                    "decision": "decay",
                }
            )
    return path


def test_mean_ci_is_a_t_interval():
    mean, lo, hi = mean_ci([np.array([1.0, 2.0]), np.array([3.0, 4.0]), np.array([5.0, 6.0, 7.0])])
    np.testing.assert_allclose(mean, [3.0, 4.0])
    np.testing.assert_allclose(hi - mean, 4.303 * 2.0 / math.sqrt(3))


def test_episodes_until_threshold():
    assert episodes_until(np.array([0.1, 0.5, 0.6]), 0.5) == 3.0
    assert math.isnan(episodes_until(np.array([0.1, 0.2]), 0.5))


def test_summary_and_plot_from_run_directories(tmp_path, capsys):
    a = write_run(tmp_path / "a", "dynamic", 0, [0.2, 0.6, 0.7], [1, 2, 3])
    b = write_run(tmp_path / "b", "dynamic", 1, [0.3, 0.4, 0.8], [0, 0, 3])
    c = write_run(tmp_path / "c", "static", 0, [0.1, 0.2, 0.3], [5, 5, 5])
    runs = {"dynamic": [read_metrics(a / "metrics.csv"), read_metrics(b / "metrics.csv")]}
    row = summary_table(runs)[0]
    assert row["episodes until goal rate > 0.5"] == "2.5 ± 0.7" and row["mean violations / episode"] == "1.5 ± 0.7"
    assert main([str(a), str(b), str(c), "-o", str(tmp_path / "fig.png")]) == 0
    assert (tmp_path / "fig.png").read_bytes()[:4] == b"\x89PNG"
    assert "| Dynamic ε (ours) | 2 | 3 |" in capsys.readouterr().out


def test_unreadable_metrics_are_one_error(tmp_path, capsys):
    (tmp_path / "empty.csv").write_text("episode,steps\n")
    assert main([str(tmp_path / "empty.csv"), "-o", str(tmp_path / "x.png")]) == 2
    assert "no episodes" in capsys.readouterr().err
    with pytest.raises(ValueError):
        read_metrics(tmp_path / "empty.csv")


def test_a_csv_written_before_assisted_goals_reads_it_as_zero(tmp_path):
    run = write_run(tmp_path / "old", "dynamic", 0, [0.1, 0.2], [1, 2])
    lines = (run / "metrics.csv").read_text().splitlines()
    column = lines[0].split(",").index("assisted_goals")
    older = [",".join(v for i, v in enumerate(line.split(",")) if i != column) for line in lines]
    (run / "metrics.csv").write_text("\n".join(older) + "\n")
    columns = read_metrics(run / "metrics.csv")
    np.testing.assert_array_equal(columns["assisted_goals"], [0.0, 0.0])
    np.testing.assert_array_equal(columns["violations"], [1.0, 2.0])
