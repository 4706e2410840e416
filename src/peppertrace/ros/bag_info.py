"""Reading a bag's index (rosbag API): what the pure demo library cannot know by itself."""
import rosbag


def bag_summary(path):
    """{"start", "end" (seconds or None when empty), "topics", "messages", "types"}."""
    with rosbag.Bag(str(path)) as bag:
        info = bag.get_type_and_topic_info()
        messages = bag.get_message_count()
        start = end = None
        if messages:
            start, end = bag.get_start_time(), bag.get_end_time()
    return {"start": start, "end": end, "messages": messages,
            "topics": sorted(info.topics),
            "types": {t: v.msg_type for t, v in info.topics.items()}}


def message_count(path):
    with rosbag.Bag(str(path)) as bag:
        return bag.get_message_count()
