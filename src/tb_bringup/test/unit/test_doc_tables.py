"""The generated tables of docs/ agree with the committed summaries behind them (docs/data/*.json)."""

import json
import shutil
from pathlib import Path

import pytest

from tb_bringup.doc_tables import main as tables_main
from tb_bringup.doc_tables import regenerate

DOCS = Path(__file__).resolve().parents[4] / "docs"


def test_every_generated_table_in_docs_matches_its_data(capsys):
    assert list(DOCS.glob("data/*.json")), "docs/data holds the summaries behind the tables"
    assert tables_main([str(DOCS), "--check"]) == 0, capsys.readouterr().out


def test_a_table_that_disagrees_with_its_data_is_named_and_rewritten(tmp_path, capsys):
    data = sorted(DOCS.glob("data/fig6_*.json"))[0]
    (tmp_path / "data").mkdir()
    shutil.copy(data, tmp_path / "data" / data.name)
    page = tmp_path / "page.md"
    page.write_text(f"# x\n\n<!-- table fig6: data/{data.name} -->\n| stale |\n<!-- /table -->\n\nafter\n")
    assert tables_main([str(page), "--check"]) == 1
    assert f"stale: {page}: table fig6: data/{data.name}" in capsys.readouterr().out
    assert "| stale |" in page.read_text()  # --check changes nothing
    assert tables_main([str(page)]) == 0
    text = page.read_text()
    assert "| stale |" not in text and text.endswith("<!-- /table -->\n\nafter\n")
    summary = json.loads(data.read_text())
    assert text.count("\n| ") == 1 + len(summary["arms"])  # a header and a row per arm (and the rule line)
    assert regenerate(page)[1] == []  # written: now it agrees


def test_a_missing_summary_or_an_unknown_kind_is_one_line_exit_2(tmp_path, capsys):
    page = tmp_path / "page.md"
    page.write_text("<!-- table fig6: data/none.json -->\n<!-- /table -->\n")
    assert tables_main([str(page)]) == 2
    assert "data/none.json: not a readable summary" in capsys.readouterr().err
    page.write_text("<!-- table fig9: data/none.json -->\n<!-- /table -->\n")
    assert tables_main([str(page)]) == 2
    assert "table kind 'fig9': expected one of ('fig6',)" in capsys.readouterr().err


@pytest.mark.parametrize("name", sorted(p.name for p in DOCS.glob("data/fig6_*.json")))
def test_each_committed_fig6_summary_says_where_and_with_what_it_ran(name):
    summary = json.loads((DOCS / "data" / name).read_text())
    protocol = summary["protocol"]
    for key in ("world", "home", "noise", "episodes", "seeds", "code_version", "machine", "date", "hand_back"):
        assert protocol.get(key) is not None, f"{name}: protocol.{key}"
    for arm in summary["arms"].values():
        assert len(arm["dwa_share_by_fifth"]) == 5 and arm["greedy_collision_fraction"] is not None
