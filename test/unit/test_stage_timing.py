"""core.stage_timing: the node's time per stage and its share outside inference."""
import threading

import pytest

from peppertrace.core.stage_timing import OVERHEAD, STAGES, StageTimes, overhead_share


def test_no_frames_no_figures():
    st = StageTimes()
    assert st.timing_ms() is None and st.overhead() is None


def test_stages_percentiles_and_the_share_outside_inference():
    st = StageTimes(frames=100)
    for k in range(100):
        st.frame(transport=0.004, receive=0.0002, wait=0.010, decode=0.00001, convert=0.0005,
                 inference=0.020 + (0.010 if k >= 95 else 0.0), lift=0.0003, arms=0.0004,
                 publish=0.0005, frame=0.035)
    t = st.timing_ms()
    assert set(t) == set(STAGES)
    assert t["inference"]["p50"] == 20.0 and t["inference"]["mean"] == pytest.approx(20.5)
    assert t["inference"]["p95"] > 20.0
    o = st.overhead()
    # Queueing and transport are waiting, not work: only the work outside inference counts.
    assert o["outside_inference_ms"] == pytest.approx(0.2 + 0.01 + 0.5 + 0.3 + 0.4 + 0.5)
    assert o["share"] == pytest.approx(o["outside_inference_ms"] / 20.5, rel=1e-3)
    assert o["share"] < o["target"] == 0.10
    assert st.totals["inference"] == pytest.approx(100 * 0.020 + 5 * 0.010)
    assert st.frames == 100


def test_feed_time_is_charged_to_the_next_frame_once():
    st = StageTimes()
    st.feed(0.003)
    st.feed(0.001)
    st.frame(inference=0.02)
    st.frame(inference=0.02)
    assert [r[STAGES.index("feed")] for r in st.recent] == [pytest.approx(0.004), 0.0]
    assert st.overhead()["stages_ms"]["feed"] == pytest.approx(2.0)


def test_feed_from_another_thread_is_never_lost():
    st = StageTimes(frames=10000)

    def feeder():
        for _ in range(2000):
            st.feed(0.001)

    t = threading.Thread(target=feeder)
    t.start()
    for _ in range(2000):
        st.frame(inference=0.02)
    t.join()
    st.frame(inference=0.02)
    assert st.totals["feed"] == pytest.approx(2.0)


def test_unknown_stage_refused_and_share_without_inference():
    with pytest.raises(ValueError, match="unknown stage"):
        StageTimes().frame(inferense=0.02)
    o = overhead_share({"convert": 0.001})
    assert o["share"] is None and set(o["stages_ms"]) == set(OVERHEAD)
