"""The Fig. 4 claims judged on summaries: the three outcomes, the 10-seed flag, baselines and bad input."""

import json

import pytest

from tb_bringup.claims import CLAIMS, judge, main


def figure(mean, half, n=5):
    return {"mean": mean, "ci95": None if half is None else [mean - half, mean + half], "n": n, "of": n}


def methods(dynamic, static, scenario, key="violations_per_episode"):
    filler = {c.key: figure(1.0, 0.1) for c in CLAIMS}
    return {m: filler | {key: f} for m, f in (("dynamic", dynamic), ("static", static), ("scenario", scenario))}


VIOLATIONS = CLAIMS[0]
GOALS = CLAIMS[1]


@pytest.mark.parametrize(
    "dynamic,static,scenario,outcome,disjoint",
    [
        (figure(5, 1), figure(18, 2), figure(16, 1), "reproduces", {"static": True, "scenario": True}),
        (figure(13, 8), figure(26, 7), figure(28, 9), "in direction only", {"static": False, "scenario": False}),
        (figure(5, 1), figure(18, 2), figure(7, 2), "in direction only", {"static": True, "scenario": False}),
        (figure(5, 1), figure(4, 0.5), figure(18, 2), "does not", {"static": False, "scenario": True}),
        (figure(None, None), figure(4, 0.5), figure(18, 2), "undefined", {"static": False, "scenario": False}),
    ],
)
def test_a_claim_reproduces_only_better_than_both_and_apart_from_both(dynamic, static, scenario, outcome, disjoint):
    v = judge(VIOLATIONS, methods(dynamic, static, scenario))
    assert (v.outcome, v.disjoint) == (outcome, disjoint)


def test_the_direction_follows_the_claim():
    # More goals are better: the violations' order would be the wrong one.
    m = methods(figure(4700, 50), figure(4200, 60), figure(4300, 40), key="total_goals")
    assert judge(GOALS, m).outcome == "reproduces"
    m = methods(figure(4200, 60), figure(4700, 50), figure(4300, 40), key="total_goals")
    v = judge(GOALS, m)
    assert v.outcome == "does not"
    # Intervals that touch (4,260) are not apart.
    assert v.cell() == (
        "**does not**: 4,200 [4,140, 4,260] against 4,700 [4,650, 4,750] (static) and 4,300 [4,260, 4,340] "
        "(scenario), disjoint from static's"
    )


def test_only_an_overlap_in_the_paper_direction_on_fewer_than_10_seeds_asks_for_more():
    overlapping = (figure(13, 8, n=5), figure(26, 7, n=5), figure(28, 9, n=5))
    assert judge(VIOLATIONS, methods(*overlapping)).more_seeds
    assert "10 seeds would settle it" in judge(VIOLATIONS, methods(*overlapping)).cell()
    settled = tuple(dict(f, n=10) for f in overlapping)
    assert not judge(VIOLATIONS, methods(*settled)).more_seeds
    wrong_way = (figure(28, 8), figure(26, 7), figure(13, 9))
    assert not judge(VIOLATIONS, methods(*wrong_way)).more_seeds  # more seeds cannot make it reproduce


def test_one_run_has_no_interval_and_nothing_is_apart():
    v = judge(VIOLATIONS, methods(figure(5, None, n=1), figure(18, None, n=1), figure(16, None, n=1)))
    assert v.outcome == "in direction only" and not any(v.disjoint.values())


def write(path, variant, ms, noise="gazebo", episodes=818):
    path.mkdir(parents=True)
    (path / "fig4_summary.json").write_text(
        json.dumps({"variant": variant, "noise": noise, "episodes": episodes, "methods": ms})
    )
    return path


def test_the_cli_tables_variants_and_borrows_baselines(tmp_path, capsys):
    full = methods(figure(5, 1), figure(18, 2), figure(16, 1))
    paper = write(tmp_path / "paper", "paper", full)
    alone = write(tmp_path / "rate", "episode_rate", {"dynamic": full["dynamic"]})
    out = tmp_path / "claims.json"
    assert main([str(paper), str(alone), "--baseline", str(paper), "--json", str(out)]) == 0
    table = capsys.readouterr().out.splitlines()
    assert table[0] == "| claim | `paper` | `episode_rate` |"
    assert [line.split(" | ")[0] for line in table[2:]] == [f"| {c.text}" for c in CLAIMS]
    assert table[2].count("**reproduces**") == 2
    judged = json.loads(out.read_text())
    assert judged["episode_rate"]["violations"]["outcome"] == "reproduces"
    assert judged["episode_rate"]["violations"]["static"]["mean"] == 18


def test_fig4_summary_carries_the_verdicts_when_it_has_all_three_methods():
    from tb_bringup.claims import claims_entry

    full = methods(figure(5, 1), figure(18, 2), figure(16, 1))
    entry = claims_entry(full)
    assert set(entry) == {c.name for c in CLAIMS} and entry["violations"]["outcome"] == "reproduces"
    assert claims_entry({"dynamic": full["dynamic"]}) is None


@pytest.mark.parametrize(
    "make,args,message",
    [
        (lambda d: None, ["missing"], "missing/fig4_summary.json: cannot read it"),
        (lambda d: (d / "bad.json").write_text("{"), ["bad.json"], "bad.json: not JSON"),
        (
            lambda d: write(d / "rate", "episode_rate", {"dynamic": methods(figure(5, 1), None, None)["dynamic"]}),
            ["rate"],
            "no static or scenario runs; give --baseline DIR whose summary has them",
        ),
        (
            lambda d: (
                write(d / "rate", "episode_rate", {"dynamic": methods(figure(5, 1), None, None)["dynamic"]}),
                write(d / "free", "noise_free", methods(figure(5, 1), figure(9, 1), figure(9, 1)), noise="none"),
            ),
            ["rate", "--baseline", "free"],
            "noise 'gazebo', but the baseline",
        ),
        (
            lambda d: write(d / "old", "paper", {"static": {"total_goals": figure(1, 1)}}),
            ["old"],
            "methods.static lacks violations_per_episode, convergence_episode",
        ),
        (
            lambda d: write(d / "static", "paper", methods(figure(5, 1), figure(9, 1), figure(9, 1))),
            ["static", "static"],
            "variant 'paper' given twice",
        ),
    ],
)
def test_bad_summaries_are_one_line_and_exit_2(tmp_path, capsys, make, args, message):
    make(tmp_path)
    assert main([str(tmp_path / a) if not a.startswith("--") else a for a in args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("claims: ") and err.count("\n") == 1 and message in err, err
