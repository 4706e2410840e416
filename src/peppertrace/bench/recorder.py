"""Recorder loss: messages published at 50 Hz against messages found in the bag."""
import time


def bench_recorder_loss(seconds=10.0, rate_hz=50.0):
    import rosbag
    import rospy
    from std_msgs.msg import String

    from peppertrace.bench._ros import private_master
    from peppertrace.ros.data_logger import RosbagDataLogger

    with private_master() as (_env, tmp):
        rospy.init_node("bench_recorder", anonymous=True, disable_signals=True)
        logger = RosbagDataLogger(f"{tmp}/data", "bench")
        logger.setup(lambda *a, **k: None)
        logger.set_topics(["/bench/loss"])
        pub = rospy.Publisher("/bench/loss", String, queue_size=100)
        bags = logger.start_recording()
        n = int(seconds * rate_hz)
        start = time.monotonic()
        for i in range(n):
            pub.publish(String(str(i)))
            time.sleep(max(0.0, start + (i + 1) / rate_hz - time.monotonic()))
        logger.stop_recording()
        with rosbag.Bag(bags[0]) as bag:
            kept = bag.get_message_count()
        rospy.signal_shutdown("benchmark done")
    return [("recorder: messages published at 50 Hz", n, "msgs", None),
            ("recorder: messages lost", n - kept, "msgs", "<= 0")]
