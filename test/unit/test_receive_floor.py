"""The receive floor of `bench skeletal_node`: real bytes over a real loopback socket."""
import math

from peppertrace.bench.receive_floor import floor_row, frame_bytes, socket_receive_ms


def test_frame_bytes_are_rgb8_colour_and_16uc1_depth():
    assert frame_bytes((1280, 720)) == (1280 * 720 * 3, 1280 * 720 * 2)


def test_the_floor_is_the_cpu_time_of_receiving_every_byte_sent():
    ms = socket_receive_ms((320, 240), fps=500.0, frames=12, warmup=2)
    assert math.isfinite(ms) and ms > 0.0


def test_the_row_sets_the_floor_against_inference():
    name, share, unit, target = floor_row("node", (1280, 720), 1.5, 15.0)
    assert share == 0.1 and unit == "ratio" and target is None
    assert "4.6 MB" in name and "1.50 ms" in name
    assert floor_row("node", (1280, 720), 1.5, 0.0)[1] is None
