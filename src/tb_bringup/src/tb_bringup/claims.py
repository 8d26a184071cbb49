"""The paper's three Fig. 4 claims for dynamic ε, judged on fig4_summary.json files (one per protocol variant).

A claim reproduces when dynamic ε's mean is better than both baselines' and its 95 % interval is disjoint from
both; it holds in direction only when the means are in the paper's order but an interval overlaps; otherwise it
does not. Only an in-direction-only verdict can turn with more seeds, so that is the one flagged for 10 seeds.

    python -m tb_bringup.claims runs/fig4_paper runs/fig4_robotis
    python -m tb_bringup.claims runs/fig4_episode_rate --baseline runs/fig4_paper   # dynamic ε trained alone

A variant that trains dynamic ε alone (its field is read only by the dynamic rule) is judged against the
baselines of `--baseline`, a summary of the same noise and episodes.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path

BASELINES = ("static", "scenario")
SEEDS_TO_SETTLE = 10  # the seeds an overlapping claim is run with before it is judged


@dataclass(frozen=True)
class Claim:
    name: str
    key: str  # the figure in fig4_summary.json's methods
    lower_is_better: bool
    text: str
    digits: int


CLAIMS = (
    Claim("violations", "violations_per_episode", True, "fewest circling-in-place violations", 1),
    Claim("goals", "total_goals", False, "most total goals", 0),
    Claim("convergence", "convergence_episode", True, "fastest goal-rate convergence", 1),
)


@dataclass(frozen=True)
class Verdict:
    claim: Claim
    outcome: str  # "reproduces" | "in direction only" | "does not" | "undefined"
    figures: dict[str, dict]  # method → its interval entry (mean, ci95, n)
    disjoint: dict[str, bool]  # baseline → dynamic ε's interval disjoint from it

    @property
    def more_seeds(self) -> bool:
        """The means are in the paper's order with an interval overlapping, on fewer seeds than SEEDS_TO_SETTLE."""
        return self.outcome == "in direction only" and min(f["n"] for f in self.figures.values()) < SEEDS_TO_SETTLE

    def cell(self) -> str:
        """The verdict with its intervals, as the claim × variant table of docs/results.md has it."""
        d = self.claim.digits

        def figure(method: str) -> str:
            f = self.figures[method]
            if f["mean"] is None:
                return "undefined"
            ci = f["ci95"]
            return f"{f['mean']:,.{d}f}" + (f" [{ci[0]:,.{d}f}, {ci[1]:,.{d}f}]" if ci else "")

        apart = [b for b in BASELINES if self.disjoint[b]]
        overlap = "disjoint" if len(apart) == 2 else "overlapping" if not apart else f"disjoint from {apart[0]}'s"
        text = (
            f"**{self.outcome}**: {figure('dynamic')} against {figure('static')} (static) and "
            f"{figure('scenario')} (scenario), {overlap}"
        )
        return text + ("; 10 seeds would settle it" if self.more_seeds else "")


class ClaimsError(ValueError):
    """A summary that cannot be judged: one line naming the file and what is missing."""


def _disjoint(a: dict, b: dict) -> bool:
    if not a["ci95"] or not b["ci95"]:
        return False  # one run has no interval: nothing is apart
    return a["ci95"][1] < b["ci95"][0] or b["ci95"][1] < a["ci95"][0]


def judge(claim: Claim, methods: dict[str, dict]) -> Verdict:
    """methods: fig4_summary.json's methods with static, scenario and dynamic."""
    figures = {m: methods[m][claim.key] for m in ("dynamic", *BASELINES)}
    dynamic = figures["dynamic"]
    disjoint = {b: dynamic["mean"] is not None and _disjoint(dynamic, figures[b]) for b in BASELINES}
    if any(f["mean"] is None for f in figures.values()):
        return Verdict(claim, "undefined", figures, disjoint)

    def better(a: float, b: float) -> bool:
        return a < b if claim.lower_is_better else a > b

    if not all(better(dynamic["mean"], figures[b]["mean"]) for b in BASELINES):
        outcome = "does not"
    elif all(disjoint.values()):
        outcome = "reproduces"
    else:
        outcome = "in direction only"
    return Verdict(claim, outcome, figures, disjoint)


def read_summary(path: Path) -> dict:
    """DIR/fig4_summary.json, or the .json file itself."""
    file = path if path.suffix == ".json" else path / "fig4_summary.json"
    try:
        summary = json.loads(file.read_text())
    except OSError as exc:
        raise ClaimsError(f"{file}: cannot read it ({exc.strerror}); run python -m tb_bringup.fig4 first") from exc
    except json.JSONDecodeError as exc:
        raise ClaimsError(f"{file}: not JSON ({exc.msg} at line {exc.lineno})") from exc
    if not isinstance(summary, dict) or not isinstance(summary.get("methods"), dict):
        raise ClaimsError(f"{file}: expected a fig4_summary.json with 'methods', got {type(summary).__name__}")
    for method, figures in summary["methods"].items():
        missing = [c.key for c in CLAIMS if c.key not in figures]
        if missing:
            raise ClaimsError(f"{file}: methods.{method} lacks {', '.join(missing)} (written by an older fig4?)")
    summary["file"] = str(file)
    return summary


def with_baseline(summary: dict, baseline: dict | None) -> dict[str, dict]:
    """The summary's methods, a baseline's static and scenario runs where it has none of its own."""
    methods = dict(summary["methods"])
    if "dynamic" not in methods:
        raise ClaimsError(f"{summary['file']}: no dynamic ε runs, so no claim of it to judge")
    missing = [b for b in BASELINES if b not in methods]
    if not missing:
        return methods
    if baseline is None:
        runs = " or ".join(missing)
        raise ClaimsError(f"{summary['file']}: no {runs} runs; give --baseline DIR whose summary has them")
    for field in ("noise", "episodes"):
        if summary.get(field) != baseline.get(field):
            raise ClaimsError(
                f"{summary['file']}: {field} {summary.get(field)!r}, but the baseline {baseline['file']} has "
                f"{baseline.get(field)!r}"
            )
    for b in missing:
        if b not in baseline["methods"]:
            raise ClaimsError(f"{baseline['file']}: no {b} runs to serve as the baseline")
        methods[b] = baseline["methods"][b]
    return methods


def verdicts(summary: dict, baseline: dict | None = None) -> list[Verdict]:
    methods = with_baseline(summary, baseline)
    return [judge(claim, methods) for claim in CLAIMS]


def claims_entry(methods: dict[str, dict]) -> dict | None:
    """fig4_summary.json's `claims`: each claim's verdict when the summary has all three methods, else None."""
    if not all(m in methods for m in ("dynamic", *BASELINES)):
        return None
    return as_json({"": [judge(claim, methods) for claim in CLAIMS]})[""]


def markdown(judged: dict[str, list[Verdict]]) -> str:
    """Claim × variant: one row per claim, one column per variant."""
    names = list(judged)
    lines = ["| claim | " + " | ".join(f"`{n}`" for n in names) + " |", "|---" * (len(names) + 1) + "|"]
    for i, claim in enumerate(CLAIMS):
        lines.append(f"| {claim.text} | " + " | ".join(judged[n][i].cell() for n in names) + " |")
    return "\n".join(lines)


def as_json(judged: dict[str, list[Verdict]]) -> dict:
    return {
        name: {
            v.claim.name: {"outcome": v.outcome, "disjoint": v.disjoint, "more_seeds": v.more_seeds}
            | {m: {"mean": f["mean"], "ci95": f["ci95"], "n": f["n"]} for m, f in v.figures.items()}
            for v in vs
        }
        for name, vs in judged.items()
    }


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        description="Judge the paper's Fig. 4 claims (violations, goals, convergence) on fig4_summary.json files.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("summaries", nargs="+", type=Path, help="fig4 output folders or their fig4_summary.json")
    p.add_argument("--baseline", type=Path, help="static and scenario runs for a variant that trained dynamic ε only")
    p.add_argument("--json", type=Path, help="also write the verdicts here")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    try:
        baseline = read_summary(args.baseline) if args.baseline else None
        judged: dict[str, list[Verdict]] = {}
        for path in args.summaries:
            summary = read_summary(path)
            name = str(summary.get("variant") or path)
            if name in judged:
                raise ClaimsError(f"{summary['file']}: variant {name!r} given twice")
            judged[name] = verdicts(summary, baseline)
    except ClaimsError as exc:
        print(f"claims: {exc}", file=sys.stderr)
        return 2
    print(markdown(judged))
    if args.json:
        args.json.write_text(json.dumps(as_json(judged), indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
