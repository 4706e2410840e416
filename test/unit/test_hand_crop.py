"""The wrist-crop hand stage (core.hand_crop, io.hand_crop) on real photos through real MediaPipe.

Photos as in test_perception_images.py (test/data/README.md): Debian opencv-doc's messi5.jpg
(his left hand spread open), basketball1.png (both hands gripping a ball), the Pose2Sim
sample's cam02 frame 0 (arms hanging, relaxed hands by the thighs), npm fingerpose's fist
(fullcurl.jpg, a hand alone). What each shows was judged by eye.
"""
from pathlib import Path

import cv2
import numpy as np
import pytest

from peppertrace.core.hand_crop import CROP_SIDE, crop_matrix, hand_square
from peppertrace.core.hands import HandOpenness, openness_from_hand21
from peppertrace.core.landmarks import L_ELBOW, L_INDEX, L_PINKY, L_WRIST

ROOT = Path(__file__).resolve().parents[2]
PHOTOS = Path("/usr/share/doc/opencv-doc/examples/data")
FIST = ROOT / ".cache/samples/fingerpose/fullcurl.jpg"
CAM02 = ROOT / ".cache/samples/pose2sim/videos/cam02.mp4"


def _pose_pixels(wrist, index, pinky, elbow):
    px = np.full((33, 2), np.nan)
    vis = np.zeros(33)
    for row, p in ((L_WRIST, wrist), (L_INDEX, index), (L_PINKY, pinky), (L_ELBOW, elbow)):
        px[row] = p
        vis[row] = 0.9
    return px, vis


def test_square_points_from_wrist_to_fingers_and_crops_upright_unmirrored():
    # A forearm along +x (elbow left of the wrist), fingers further right, index above pinky.
    px, vis = _pose_pixels((300, 200), (330, 195), (330, 207), (200, 200))
    cx, cy, side, ux, uy = hand_square(px, vis, "left_hand")
    assert (ux, uy) == pytest.approx((1.0, 0.03), abs=0.01)
    assert side == pytest.approx(100.0)              # the forearm, longer than 2.7x the hand
    assert cx > 300 and cy == pytest.approx(200, abs=3)
    m = crop_matrix((cx, cy, side, ux, uy))
    top = m @ (CROP_SIDE / 2, 0.0, 1.0)              # the crop's top edge: toward the fingers
    bottom = m @ (CROP_SIDE / 2, CROP_SIDE, 1.0)
    assert top[0] > cx > bottom[0]
    assert np.linalg.det(m[:, :2]) > 0, "a mirrored crop would turn a left hand into a right"


def test_hand_not_seen_by_pose_gets_no_square():
    px, vis = _pose_pixels((300, 200), (330, 195), (330, 207), (200, 200))
    vis[L_INDEX] = 0.2
    assert hand_square(px, vis, "left_hand") is None
    px[L_INDEX] = np.nan
    vis[L_INDEX] = 0.9
    assert hand_square(px, vis, "left_hand") is None
    assert hand_square(px, vis, "right_hand") is None


@pytest.fixture(scope="module")
def landmarker():
    from peppertrace.io.hand_crop import HandLandmarker
    lm = HandLandmarker("full")
    yield lm
    lm.close()


@pytest.fixture(scope="module")
def pose():
    from peppertrace.io.pose import PoseEstimator
    est = PoseEstimator(model="full", threads=1, static_image_mode=True)

    def run(bgr):
        res = est.process(bgr)
        assert res is not None, "nobody found"
        return res

    yield run
    est.close()


def _stage(landmarker, every=1):
    from peppertrace.io.hand_crop import HandCropStage
    return HandCropStage(every=every, landmarker=landmarker)


def _cam02():
    cap = cv2.VideoCapture(str(CAM02))
    ok, frame = cap.read()
    cap.release()
    assert ok, f"{CAM02} unreadable: run scripts/fetch_sample.py (make setup)"
    return frame


def test_fist_crop_reads_closed(landmarker):
    fist = cv2.cvtColor(cv2.imread(str(FIST)), cv2.COLOR_BGR2RGB)
    hand = landmarker.landmarks(fist)
    assert hand is not None and hand.shape == (21, 3)
    assert openness_from_hand21(hand) < 0.2          # measured 0.0


def test_whole_person_open_and_relaxed_hands_read_open(landmarker, pose):
    messi = cv2.imread(str(PHOTOS / "messi5.jpg"))
    out = _stage(landmarker).process(messi, "bgr", pose(messi))
    assert out["left_hand"] is not None, "the spread left hand was not found in its crop"
    assert openness_from_hand21(out["left_hand"]) > 0.6     # measured 0.86
    frame = _cam02()
    relaxed = _stage(landmarker).process(frame, "bgr", pose(frame))
    found = [openness_from_hand21(h) for h in relaxed.values() if h is not None]
    assert found, "neither relaxed hand was found in its crop"
    # A relaxed hand is half curled (measured 0.51 and 0.71): not read as a fist.
    assert all(v > 0.3 for v in found), found


def test_hysteresis_holds_a_still_hand_through_both_models(landmarker, pose):
    """The same spread hand on noisy copies of the photo (Pose and the hand model each
    jitter): the command does not move."""
    messi = cv2.imread(str(PHOTOS / "messi5.jpg"))
    rng = np.random.default_rng(0)
    hand = HandOpenness("L")
    stage = _stage(landmarker)
    commands, raws = [], []
    for i in range(5):
        img = messi if i == 0 else np.clip(messi + rng.normal(0, 3, messi.shape), 0,
                                           255).astype(np.uint8)
        res = pose(img)
        h21 = stage.process(img, "bgr", res)["left_hand"]
        assert h21 is not None
        raws.append(openness_from_hand21(h21))
        commands.append(hand.update(_world(res), res.visibility, hand21=h21))
    assert max(raws) > min(raws), "no jitter at all: the noise did not reach the models"
    assert len(set(commands)) == 1, (commands, raws)


def _world(res):
    pts = res.world.copy()
    pts[~(res.visibility >= 0.5)] = np.nan
    return pts


def test_missing_hand_holds_then_falls_back_to_pose_points(landmarker, pose):
    """The hand painted out of its crop (Pose's landmarks still place it there): the stage
    finds no hand, the crop reading holds for hold_frames, then the Pose points take over;
    a hand Pose does not see is not read at all."""
    ball = cv2.imread(str(PHOTOS / "basketball1.png"))
    res = pose(ball)
    stage = _stage(landmarker)
    h21 = stage.process(ball, "bgr", res)["right_hand"]
    assert h21 is not None and openness_from_hand21(h21) < 0.4   # the grip: measured 0.02
    painted = ball.copy()
    cx, cy, side, _, _ = hand_square(res.pixels, res.visibility, "right_hand")
    cv2.circle(painted, (int(cx), int(cy)), int(side * 0.75), (128, 128, 128), -1)
    assert stage.process(painted, "bgr", res)["right_hand"] is None
    assert stage.variant["right_hand"] == 1      # its next read: cut the next way
    pts, vis = _world(res), res.visibility
    hand = HandOpenness("R", hold_frames=3)
    gripped = hand.update(pts, vis, hand21=h21)
    held = [hand.update(pts, vis, hand21=None) for _ in range(3)]
    assert held == [gripped] * 3
    pose_only = HandOpenness("R").update(pts, vis)
    assert pose_only > gripped + 0.3     # Pose's points read this grip open (measured 0.87)
    assert hand.update(pts, vis, hand21=None) > gripped
    blind = vis.copy()
    blind[[16, 18, 20]] = 0.1
    tried = stage.counts["tried"]
    assert stage.process(ball, "bgr", res._replace(visibility=blind))["right_hand"] is None
    assert stage.counts["tried"] == tried + 1        # the left hand only
    assert hand.update(pts, blind, hand21=None) is None
    # A crop reading while the frame's landmarks lack the hand (no depth there): not seen.
    assert hand.update(pts, blind, hand21=h21) is None


def test_hands_take_turns_at_a_reduced_rate(landmarker, pose):
    messi = cv2.imread(str(PHOTOS / "messi5.jpg"))
    res = pose(messi)
    stage = _stage(landmarker, every=4)
    read = [{g for g, v in stage.process(messi, "bgr", res).items() if v is not None}
            for _ in range(8)]
    assert read[0] == {"left_hand"} and read[4] == {"left_hand"}
    assert read[2] == {"right_hand"} and read[6] == {"right_hand"}
    assert "right_hand" not in read[0] and not read[1] and not read[3]
    assert stage.counts["tried"] == 4 and stage.counts["found"] >= 2


@pytest.mark.parametrize("crops", [True, False])
def test_skeletal_pipeline_takes_the_hands_from_the_crops_when_switched_on(crops):
    """The pipeline the offline command and the live node share (io.skeletal): with
    hand_crops the gripping right hand is commanded nearly closed from the frame after the
    crop was read (the read comes after a frame's command); without, from Pose's points,
    nearly open (measured 0.02 and 0.96)."""
    from peppertrace.core import skeletal_config
    from peppertrace.core.pepper import IMITATED_JOINTS
    from peppertrace.io.skeletal import SkeletalPipeline
    cfg = skeletal_config.from_dict({"filter": "none", "inference_threads": 1,
                                     "hand_crops": crops, "hand_crop_every": 1})
    image = cv2.imread(str(PHOTOS / "basketball1.png"))
    pipe = SkeletalPipeline(cfg)
    try:
        first = pipe.process(image, 0.0)
        read_s = pipe.last_stages["hands"]
        res = pipe.process(image, 0.1)
    finally:
        pipe.close()
    assert res.groups["right_hand"]
    rhand = IMITATED_JOINTS.index("RHand")
    assert first.command[rhand] > 0.6, first.command[rhand]   # no crop read before it
    assert (res.command[rhand] < 0.4) if crops else (res.command[rhand] > 0.6)
    assert (read_s > 0) == crops
    assert (pipe.hand_crops is not None) == crops


def test_the_live_gate_keeps_the_hand_model_off_while_a_frame_waits():
    """The live node reads the hands after a frame's command (defer_hands, then read_hands)
    and passes hands_now (it allows the hand stage's cost only if it ends before the next
    camera frame is due): refused, the hands keep their Pose reading; allowed, the crop
    reads them for the next frame, and from then on the gate is told what a read costs."""
    from peppertrace.core import skeletal_config
    from peppertrace.core.pepper import IMITATED_JOINTS
    from peppertrace.io.skeletal import SkeletalPipeline
    cfg = skeletal_config.from_dict({"filter": "none", "inference_threads": 1,
                                     "hand_crops": True, "hand_crop_every": 1})
    image = cv2.imread(str(PHOTOS / "basketball1.png"))
    pipe = SkeletalPipeline(cfg)
    asked = []
    commands = []

    def frame(t, allow):
        commands.append(pipe.process(image, t, defer_hands=True).command)
        pipe.read_hands(lambda cost: asked.append(cost) or allow)

    try:
        frame(0.0, False)
        tried = pipe.hand_crops.counts["tried"]
        frame(0.1, True)
        read_s = pipe.hand_crops.read_s
        frame(0.2, False)
    finally:
        pipe.close()
    assert tried == 0
    # Not timed before the first read; then both hands' turn (every 1): two reads' cost.
    assert asked[:2] == [None, None]
    assert asked[2] == pytest.approx(2 * read_s) and asked[2] > 0
    assert pipe.hand_crops.read_s < read_s          # refused: relaxed (its next test)
    rhand = IMITATED_JOINTS.index("RHand")
    # Frames 1 and 2 from Pose's points; frame 3 from the crops read after frame 2.
    assert commands[0][rhand] > 0.6 and commands[1][rhand] > 0.6
    assert commands[2][rhand] < commands[1][rhand] - 0.2


def test_a_frames_hand_cost_is_the_recent_read_on_a_hands_turn_and_nothing_between():
    """Each hand reads once in `every` frames, the two taking turns: due_s is the recent cost
    of a read on a hand's turn (None before any read was timed) and 0 on the frames between,
    where the pipeline does not ask the live gate at all."""
    from peppertrace.io.hand_crop import HandCropStage

    stage = HandCropStage(every=4, landmarker=object())
    assert stage.due_s() is None                  # the left hand's turn, never timed
    stage._timed(0.010)
    assert stage.due_s() == pytest.approx(0.010)
    stage._timed(0.020)                           # the newest read weighs a quarter
    assert stage.read_s == pytest.approx(0.0125)
    turns = []
    for _ in range(8):
        turns.append(stage.due_s() != 0.0)
        stage.frame += 1
    assert turns == [True, False, True, False] * 2


def test_a_slow_read_does_not_keep_the_hands_out_for_good():
    """Only a read times the hand model again: after one slow read (60 ms) the estimate of
    both hands' reads (every 1) is above what the camera leaves (30 ms), and each refusal
    relaxes it until a read is let through to be timed."""
    from peppertrace.io.hand_crop import HandCropStage

    stage = HandCropStage(every=1, landmarker=object())
    stage._timed(0.010)
    stage._timed(0.060)
    budget, refusals = 0.030, 0
    while stage.due_s() > budget:
        stage.refused()
        refusals += 1
        assert refusals < 20, "the hands never read again"
    assert 3 <= refusals <= 10, refusals
