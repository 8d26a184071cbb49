"""The generated tables of docs/: each is written from committed summaries (docs/data/*.json, as the runners write
them), between marker lines in a Markdown file:

    <!-- table fig6: data/fig6_maze_gazebo.json data/fig6_maze_gazebo_300.json -->
    ... (generated) ...
    <!-- /table -->

    python -m tb_bringup.doc_tables docs            # rewrite every marked table in place
    python -m tb_bringup.doc_tables docs --check    # exit 1 naming each table that disagrees with its data

Paths are relative to the Markdown file. A table's kind (`fig6`) says which columns it has; each summary gives one
row per arm, with the setting, code version, machine and date it was run with."""

from __future__ import annotations

import argparse
import json
import re
import sys
from collections.abc import Callable
from pathlib import Path

from tb_bringup.fig6_summary import ARMS
from tb_bringup.results import markdown_table

REGION = re.compile(r"^<!-- table (?P<kind>[\w-]+): (?P<files>[^>]*?) -->\n(?P<body>.*?)^<!-- /table -->$", re.M | re.S)


class TableError(ValueError):
    pass


def _number(value, digits: int = 2) -> str:
    return "—" if value is None else f"{value:.{digits}f}"


def _interval(mean, ci, digits: int = 1) -> str:
    if mean is None:
        return "—"
    if not ci or ci[0] == ci[1]:
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} [{ci[0]:.{digits}f}, {ci[1]:.{digits}f}]"


def _teaching(protocol: dict) -> str:
    """The assisted arm's learner options that teach (docs/method.md), or the paper's learner."""
    learner = {
        **(protocol.get("overrides") or {}).get("learner", {}),
        **(protocol.get("assisted_overrides") or {}).get("learner", {}),
    }
    parts = ["takeover terminal"] if learner.get("takeover_terminal") else []
    if learner.get("blocked_actions", "none") != "none":
        parts.append(f"blocked {learner['blocked_actions']}")
    if learner.get("blocked_distance"):
        parts.append(f"blocked at {learner['blocked_distance']} m")
    return " + ".join(parts) or "the paper's learner"


def _setting(protocol: dict) -> str:
    return (
        f"{protocol['world']}, {protocol['noise']}, {protocol['localization']}, {protocol['episodes']} ep., "
        f"hand-back {protocol.get('hand_back', 'ours')}, {_teaching(protocol)}"
    )


def _provenance(protocol: dict) -> str:
    return f"{protocol.get('code_version') or '?'}, {protocol.get('machine') or '?'}, {protocol.get('date') or '?'}"


def fig6_rows(summary: dict) -> list[dict[str, str]]:
    protocol = summary["protocol"]
    rows = []
    for key, arm in summary["arms"].items():
        homes = arm["drive_home_attempts"]
        fifths = arm.get("dwa_share_by_fifth") or [None]
        rows.append(
            {
                "setting": _setting(protocol),
                "arm": ARMS[key],
                "runs": str(arm["seeds"]),
                "episodes": f"{arm['episodes_mean']:.0f}" if key == "dql_steps" else str(arm["episodes"]),
                "agent steps / run": f"{arm['steps_mean']:.0f}",
                "goals (mean [95% CI])": _interval(arm["goals_mean"], arm["goals_ci95"]),
                "collision episodes": _number(arm["collision_episode_fraction"]),
                "contacts": "—" if arm["contacts"] is None else str(arm["contacts"]),
                "drives home reached": "—" if homes is None else f"{homes - arm['drive_home_failures']} of {homes}",
                "DWA share (last fifth)": f"{_number(arm['dwa_step_share'])} ({_number(fifths[-1])})",
                "greedy alone: goals": _interval(arm["greedy_goals_mean"], arm.get("greedy_goals_ci95")),
                "greedy alone: collision episodes": _interval(
                    arm["greedy_collision_fraction"], arm.get("greedy_collision_ci95"), 2
                ),
                "code, machine, date": _provenance(protocol),
            }
        )
    return rows


KINDS: dict[str, Callable[[dict], list[dict[str, str]]]] = {"fig6": fig6_rows}


def render(kind: str, files: list[Path]) -> str:
    if kind not in KINDS:
        raise TableError(f"table kind {kind!r}: expected one of {tuple(KINDS)}")
    rows: list[dict[str, str]] = []
    for path in files:
        try:
            summary = json.loads(path.read_text())
        except (OSError, ValueError) as exc:
            raise TableError(f"{path}: not a readable summary ({exc})") from None
        rows += KINDS[kind](summary)
    if not rows:
        raise TableError(f"table {kind}: no rows in {[str(f) for f in files]}")
    return markdown_table(rows) + "\n"


def regenerate(markdown: Path) -> tuple[str, list[str]]:
    """The file's text with every marked table written anew, and the names of the tables that changed."""
    text = markdown.read_text()
    changed: list[str] = []

    def table(m: re.Match) -> str:
        files = [markdown.parent / f for f in m["files"].split()]
        body = render(m["kind"], files)
        if body != m["body"]:
            changed.append(f"{markdown}: table {m['kind']}: {m['files']}")
        return f"<!-- table {m['kind']}: {m['files']} -->\n{body}<!-- /table -->"

    return REGION.sub(table, text), changed


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("docs", nargs="?", default="docs", help="a folder of Markdown files (or one file)")
    p.add_argument("--check", action="store_true", help="change nothing; exit 1 if a table disagrees with its data")
    args = p.parse_args(argv)
    root = Path(args.docs)
    files = sorted(root.glob("**/*.md")) if root.is_dir() else [root]
    stale: list[str] = []
    try:
        for md in files:
            text, changed = regenerate(md)
            stale += changed
            if changed and not args.check:
                md.write_text(text)
    except TableError as exc:
        print(f"doc_tables: {exc}", file=sys.stderr)
        return 2
    for line in stale:
        print(("stale: " if args.check else "wrote: ") + line)
    return 1 if args.check and stale else 0


if __name__ == "__main__":
    sys.exit(main())
