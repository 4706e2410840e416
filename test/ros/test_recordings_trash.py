"""The recorder's library object: DELETE_DEMO keeps the bags in data_dir/.trash/, and
purge_trash_days empties old trash at start (setup) and after each delete, saying so."""
import os
import time

from peppertrace.ros.recordings import RosRecordingsLibrary


def _bag(path):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"bag")
    return path


def test_purge_at_setup_and_after_delete(tmp_path):
    said = []
    old = tmp_path / ".trash" / f"{int(time.time()) - 40 * 86400}_old" / "demo_1_a.bag"
    _bag(old)
    recent = _bag(tmp_path / ".trash" / f"{int(time.time()) - 86400}_recent" / "demo_1_a.bag")
    library = RosRecordingsLibrary(tmp_path, purge_trash_days=30,
                             display=lambda *a: said.append(a))
    library.setup(lambda *a, **k: None)
    assert not old.parent.exists() and recent.exists()
    assert said and said[-1][0] == "INFO" and "emptied 1 demo(s)" in said[-1][2]
    _bag(tmp_path / "wave" / "demo_1_a.bag")
    moved = library.delete("wave")
    assert [p.name for p in moved] == ["demo_1_a.bag"]
    assert [d["name"] for d in library.list()] == []
    assert len(os.listdir(tmp_path / ".trash")) == 2      # recent + wave


def test_no_purge_without_the_setting(tmp_path):
    old = _bag(tmp_path / ".trash" / "1_old" / "demo_1_a.bag")
    RosRecordingsLibrary(tmp_path).setup(lambda *a, **k: None)
    assert old.exists()
