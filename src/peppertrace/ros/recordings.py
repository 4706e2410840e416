"""The demo library on disk, with each bag's length and topics read by rosbag."""
from pathlib import Path

from peppertrace.core import recordings as lib
from peppertrace.core.interfaces import RecordingsLibrary
from peppertrace.ros.bag_info import bag_summary


class RosRecordingsLibrary(RecordingsLibrary):
    def __init__(self, data_dir):
        self.data_dir = Path(data_dir).expanduser()

    def list(self):
        return [d.to_dict() for d in lib.list_demos(self.data_dir, info_of=bag_summary)]

    def delete(self, name):
        return lib.delete_demo(self.data_dir, name)

    def rename(self, old, new):
        return lib.rename_demo(self.data_dir, old, new)
