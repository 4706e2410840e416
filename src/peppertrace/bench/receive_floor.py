"""The floor under the skeletal node's "receive" stage, for `bench skeletal_node`.

A camera frame's colour and aligned depth (4.6 MB at 1280x720) reach a ROS 1 node over TCP
(TCPROS), and the receiving process pays the kernel for every byte: socket buffers, the
copy out of them, the wake-ups. This measures that cost with no ROS at all: a thread sends
the frame's two messages over loopback TCP at the camera's rate and this thread receives
each into one buffer used again (one ``recv_into`` with MSG_WAITALL a message, the cheapest
way Python has and what ros/image_receive.DirectRead does). Its CPU time a frame is what any
Python subscriber of those topics pays before doing anything with them; the node's own
receive stage sits on top of it. Printed beside the node's work outside inference, it shows
how much of the 10% target the transport alone takes.
"""
import socket
import threading
import time

import numpy as np


def frame_bytes(size):
    """Bytes of one frame's rgb8 colour and 16UC1 aligned depth at ``size`` (w, h)."""
    w, h = size
    return (3 * w * h, 2 * w * h)


def _send(sock, messages, fps, frames):
    with sock:
        start = time.monotonic()
        for n in range(frames):
            time.sleep(max(0.0, start + n / fps - time.monotonic()))
            for m in messages:
                sock.sendall(m)


def socket_receive_ms(size, fps=30.0, frames=90, warmup=15):
    """Median CPU ms this thread spends receiving one frame's bytes over loopback TCP."""
    sizes = frame_bytes(size)
    with socket.create_server(("127.0.0.1", 0)) as server:
        sender = socket.create_connection(server.getsockname())
        peer, _ = server.accept()
    messages = [np.random.default_rng(i).integers(0, 255, n, np.uint8).tobytes()
                for i, n in enumerate(sizes)]
    thread = threading.Thread(target=_send, args=(sender, messages, fps, frames), daemon=True)
    buffers = [memoryview(np.empty(n, np.uint8)) for n in sizes]
    cpu = []
    with peer:
        thread.start()
        for _ in range(frames):
            t0 = time.thread_time()
            for buf, n in zip(buffers, sizes):
                got = 0
                while got < n:
                    k = peer.recv_into(buf[got:], n - got, socket.MSG_WAITALL)
                    if not k:
                        raise ConnectionError("the sender closed the socket early")
                    got += k
            cpu.append(time.thread_time() - t0)
        thread.join()
    if any(bytes(buf) != m for buf, m in zip(buffers, messages)):
        raise RuntimeError("the bytes received are not the bytes sent")
    return 1000.0 * float(np.median(cpu[warmup:]))


def floor_row(tag, size, floor_ms, inference_ms):
    """The bench row: the floor against the node's mean inference time in the same run."""
    mb = sum(frame_bytes(size)) / 1e6
    share = round(floor_ms / inference_ms, 3) if inference_ms > 0 else None
    return (f"{tag} receive floor: one frame's {mb:.1f} MB over loopback TCP, no ROS "
            f"({floor_ms:.2f} ms) / inference", share, "ratio", None)
