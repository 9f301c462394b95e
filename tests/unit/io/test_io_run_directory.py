"""Run folder layout (lazy sub-folders, resolved case) and the log file handler."""

from __future__ import annotations

import logging
import re

from aajet.io import RunDirectory, attach_log_file, detach_log_file


def test_folders_are_created_only_when_asked_for(tmp_path):
    run = RunDirectory(tmp_path / "results" / "zhu2021_baseline")
    assert not run.root.exists()
    assert run.resolved_case_path == run.root / "case.resolved.toml"
    assert run.log_path == run.root / "log.txt" and run.report_path == run.root / "report.md"
    assert not run.root.exists()  # file paths create nothing
    assert run.statistics_file("axial.csv") == run.root / "statistics" / "axial.csv"
    assert sorted(p.name for p in run.root.iterdir()) == ["statistics"]
    for name in ("fields", "particles", "figures", "checkpoints"):
        assert getattr(run, name) == run.root / name and (run.root / name).is_dir()
    assert run.figure_file("g_star.png").parent == run.root / "figures"


def test_resolved_case_is_written_atomically(tmp_path):
    run = RunDirectory(tmp_path / "run")
    path = run.write_resolved_case('# aajet 0.1.0 case file\n[case]\nname = "x"')
    assert path.read_text() == '# aajet 0.1.0 case file\n[case]\nname = "x"\n'
    run.write_resolved_case("[case]\n")
    assert path.read_text() == "[case]\n"
    assert [p.name for p in run.root.iterdir()] == ["case.resolved.toml"]


def test_log_file_appends_with_timestamps_and_levels(tmp_path):
    library = logging.getLogger("aajet")
    level_before = library.level
    child = logging.getLogger("aajet.simulation")
    handler = attach_log_file(tmp_path / "run")
    child.info("step %d", 100)
    child.warning("slow")
    child.debug("hidden")
    detach_log_file(handler)
    child.info("after detach")
    assert library.level == level_before
    assert handler not in library.handlers
    handler = attach_log_file(tmp_path / "run")  # a resumed run appends
    child.error("resumed")
    detach_log_file(handler)
    lines = (tmp_path / "run" / "log.txt").read_text().splitlines()
    stamp = r"\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d{3}"
    expected = [
        ("INFO", "step 100"),
        ("WARNING", "slow"),
        ("ERROR", "resumed"),
    ]
    assert len(lines) == len(expected)
    for line, (level, message) in zip(lines, expected, strict=True):
        assert re.fullmatch(rf"{stamp} {level:<8} aajet\.simulation: {message}", line), line
