"""atomic_write: the old file or the new one, and no temporary file left on any failure."""

from pathlib import Path

import pytest

from rlanimate.atomic import atomic_write


def test_writes_and_replaces(tmp_path: Path) -> None:
    path = tmp_path / "a.json"
    atomic_write(path, "old")
    atomic_write(path, b"new")
    assert path.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json"]


def test_a_failed_writer_leaves_the_old_file_and_no_temporary(tmp_path: Path) -> None:
    path = tmp_path / "ckpt.pt"
    path.write_text("old")

    def half(tmp: Path) -> None:
        tmp.write_text("half")
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        atomic_write(path, half)
    assert path.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ckpt.pt"]


def test_a_folder_in_the_way_is_an_error_and_leaves_no_temporary(tmp_path: Path) -> None:
    (tmp_path / "agent.json").mkdir()
    with pytest.raises(OSError):
        atomic_write(tmp_path / "agent.json", "{}")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["agent.json"]
    assert (tmp_path / "agent.json").is_dir()
