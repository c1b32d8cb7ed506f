"""The README's results table is the one docs/results/metrics.json derives, and the script that
writes it replaces only what lies between its markers."""

import json

import pytest

from rlanimate import results_table as rt

README = rt.REPO / "README.md"


def test_the_readme_table_is_derived_from_the_report_record():
    record = json.loads(rt.RECORD.read_text())
    assert rt.readme_table(README.read_text()) == rt.table(record)


def test_every_run_and_baseline_has_a_row_with_test_and_seen_numbers():
    record = json.loads(rt.RECORD.read_text())
    names = [name for name, _, _ in rt.rows(record)]
    for run in record["runs"]:
        assert any(n.startswith(f"{run['label']}: agent") for n in names), run["label"]
    for baseline in (
        "nearest training clip",
        "procedural generator",
        "first frame held",
        "best training clip",
    ):
        assert baseline in names
    for name, test, seen in rt.rows(record):
        # A seen clip is portrayed in its own style: no style is fitted to it.
        assert test is not None and (seen is not None or "fitted" in name), name
        assert 0 < test["meanJointErrorCm"] < 100 and (seen is None or seen["score"] <= 100), name


def test_writes_between_the_markers_only_and_refuses_a_readme_without_them(tmp_path):
    record = json.loads(rt.RECORD.read_text())
    readme = tmp_path / "README.md"
    readme.write_text(f"# title\n\n{rt.BEGIN}\nold\n{rt.END}\n\nafter\n")
    assert rt.main([str(rt.RECORD), "--readme", str(readme)]) == 0
    text = readme.read_text()
    assert text.startswith("# title\n\n") and text.endswith("\n\nafter\n")
    assert rt.readme_table(text) == rt.table(record)
    readme.write_text("# no markers\n")
    assert rt.main([str(rt.RECORD), "--readme", str(readme)]) == 2
    assert readme.read_text() == "# no markers\n"
    with pytest.raises(ValueError, match="no results table"):
        rt.readme_table("nothing here")
