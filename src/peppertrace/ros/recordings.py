"""The demo library on disk, with each bag's length and topics read by rosbag."""
from pathlib import Path

from peppertrace.core import recordings as lib
from peppertrace.core.interfaces import RecordingsLibrary
from peppertrace.ros.bag_info import bag_summary

COMPONENT = "Data Logger"


class RosRecordingsLibrary(RecordingsLibrary):
    """`purge_trash_days`: deleted demos older than this leave `.trash/` (None: kept)."""

    def __init__(self, data_dir, purge_trash_days=None, display=None):
        self.data_dir = Path(data_dir).expanduser()
        self.purge_trash_days = purge_trash_days
        self.display = display

    def setup(self, post):
        self.post = post
        self.purge()

    def purge(self):
        if self.purge_trash_days is None:
            return []
        try:
            removed = lib.purge_trash(self.data_dir, self.purge_trash_days)
        except OSError as exc:
            removed = []
            self._show("WARN", f"cannot empty {lib.trash_dir(self.data_dir)} ({exc}): check "
                               "its permissions")
        if removed:
            self._show("INFO", f"emptied {len(removed)} demo(s) deleted more than "
                               f"{self.purge_trash_days:g} days ago from "
                               f"{lib.trash_dir(self.data_dir)}")
        return removed

    def _show(self, level, text):
        if self.display is not None:
            self.display(level, COMPONENT, text)

    def list(self):
        return [d.to_dict() for d in lib.list_demos(self.data_dir, info_of=bag_summary)]

    def delete(self, name):
        moved = lib.delete_demo(self.data_dir, name)
        self.purge()
        return moved

    def rename(self, old, new):
        return lib.rename_demo(self.data_dir, old, new)
