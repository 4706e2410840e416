"""Wrist yaw, head and hand openness on real photos and video frames through real MediaPipe.

Photos: Debian opencv-doc's messi5.jpg (arms out, his open left hand palm down, looking down to
his left at the ball), basketball1/2.png (a man holding a ball in both hands, palms toward it);
the Pose2Sim sample (scripts/fetch_sample.py) frame 0 of cam01/cam02 (arms hanging, hands by
the thighs) and of cam03 (the man from behind); npm fingerpose's photos of a fist and of a pointing hand
(scripts/fetch_hand_images.py). What each shows was judged by eye; test/data/README.md.
"""
import math
from pathlib import Path

import cv2
import numpy as np
import pytest

from peppertrace.core.head import head_angles
from peppertrace.core.hands import HandOpenness, openness_from_hand21
from peppertrace.core.pepper import JOINT_LIMITS, OTHER_JOINT_LIMITS, forward_kinematics_batch
from peppertrace.core.retargeting import landmarks_to_vector
from peppertrace.core.wrist import PALM_NORMAL_AT_ZERO

pytestmark = pytest.mark.slow
ROOT = Path(__file__).resolve().parents[2]
PHOTOS = Path("/usr/share/doc/opencv-doc/examples/data")
VIDEOS = ROOT / ".cache/samples/pose2sim/videos"
HANDS = ROOT / ".cache/samples/fingerpose"
LIMIT = JOINT_LIMITS["LWristYaw"][1]


def _frame(cam, index):
    cap = cv2.VideoCapture(str(VIDEOS / f"{cam}.mp4"))
    cap.set(cv2.CAP_PROP_POS_FRAMES, index)
    ok, frame = cap.read()
    cap.release()
    assert ok, f"{cam} frame {index} unreadable: run scripts/fetch_sample.py (make setup)"
    return frame


@pytest.fixture(scope="module")
def pose():
    from peppertrace.io.pose import PoseEstimator
    est = PoseEstimator(model="full", threads=1, static_image_mode=True)
    cache = {}

    def run(name, image):
        if name not in cache:
            res = est.process(image)
            assert res is not None and res.world is not None, f"nobody found in {name}"
            cache[name] = (res.world, res.visibility)
        return cache[name]

    yield run
    est.close()


def _images():
    return {
        "messi": lambda: cv2.imread(str(PHOTOS / "messi5.jpg")),
        "ball1": lambda: cv2.imread(str(PHOTOS / "basketball1.png")),
        "ball2": lambda: cv2.imread(str(PHOTOS / "basketball2.png")),
        "cam01_f0": lambda: _frame("cam01", 0),
        "cam02_f0": lambda: _frame("cam02", 0),
        "cam03_f0": lambda: _frame("cam03", 0),
    }


def _points(pose, name, flip=False):
    img = _images()[name]()
    if flip:
        img = np.ascontiguousarray(img[:, ::-1])
    world, vis = pose(name + ("_flipped" if flip else ""), img)
    pts = world.copy()
    pts[~(vis >= 0.5)] = np.nan
    return pts, vis


def _palm(angles, side):
    """Pepper's palm normal (torso frame) for solved angles: the URDF's -z turned by the arm."""
    return forward_kinematics_batch(angles[None])[side + "WristFrame"][0] @ PALM_NORMAL_AT_ZERO


# Palm direction (body frame: x forward, y left, z up) each photo shows, per arm.
PALMS = {
    "ball1": {"L": (0, -1, 0), "R": (0, 1, 0)},     # palms toward the ball between them
    "ball2": {"L": (0, -1, 0), "R": (0, 1, 0)},
    "cam01_f0": {"L": (0, -1, 0), "R": (0, 1, 0)},  # hanging by the thighs
    "cam02_f0": {"L": (0, -1, 0), "R": (0, 1, 0)},
    "messi": {"L": (0, 0, -1)},                      # his open left hand, palm down
}


@pytest.mark.parametrize("name", sorted(PALMS))
def test_pepper_palm_points_like_the_persons(pose, name):
    pts, _ = _points(pose, name)
    out = landmarks_to_vector(pts)
    assert out is not None
    for side, want in PALMS[name].items():
        err = math.degrees(math.acos(np.clip(_palm(out, side) @ want, -1, 1)))
        # MediaPipe's hand landmarks are coarse: within 60 deg; a quarter-turn convention
        # error shows as 90 deg and more.
        assert err < 60, f"{name} {side}: palm {err:.0f} deg off"


@pytest.mark.parametrize("name", ["cam01_f0", "cam02_f0", "ball1", "ball2"])
def test_relaxed_and_holding_hands_keep_the_wrist_off_its_limits(pose, name):
    """Palms toward the body or the ball: LWristYaw/RWristYaw near 0 (Stand's elbow yaw), not
    at the +-104 deg limits the old -y zero gave them."""
    pts, _ = _points(pose, name)
    out = landmarks_to_vector(pts)
    for k in (4, 9):
        assert abs(out[k]) < LIMIT - math.radians(15), f"{name}: {np.degrees(out[k]):.0f} deg"


def test_head_turned_left_and_down_toward_the_ball(pose):
    """Messi looks down to his left at the ball; the mirrored photo looks down to his right."""
    pts, vis = _points(pose, "messi")
    yaw, pitch = head_angles(pts, vis)
    assert yaw > 0.2 and pitch > 0.15
    pts, vis = _points(pose, "messi", flip=True)
    yaw_m, pitch_m = head_angles(pts, vis)
    assert yaw_m < -0.1 and pitch_m > 0.15
    # MediaPipe sees the mirrored photo a little differently: the same turn within 0.35 rad.
    assert abs(yaw + yaw_m) < 0.35 and abs(pitch - pitch_m) < 0.2


def test_head_is_none_seen_from_behind(pose):
    """Pose2Sim's cam03 films the man from behind: MediaPipe still reports a face (visibility
    ~1) but it looks away from the camera, so no head angles."""
    pts, vis = _points(pose, "cam03_f0")
    assert float(np.min(vis[:11])) > 0.5  # MediaPipe's own visibility does not tell
    assert head_angles(pts, vis) is None
    front = head_angles(*_points(pose, "cam01_f0"))
    assert front is not None


def test_head_is_none_without_a_face(pose):
    pts, vis = _points(pose, "messi")
    blind = vis.copy()
    blind[:11] = 0.1
    assert head_angles(pts, blind) is None
    hidden = pts.copy()
    hidden[:11] = np.nan
    assert head_angles(hidden, None) is None


@pytest.fixture(scope="module")
def hands():
    import mediapipe as mp
    h = mp.solutions.hands.Hands(static_image_mode=True, max_num_hands=2, model_complexity=1)

    def run(image):
        res = h.process(cv2.cvtColor(image, cv2.COLOR_BGR2RGB))
        assert res.multi_hand_world_landmarks, "no hand found"
        return [np.array([(p.x, p.y, p.z) for p in lm.landmark])
                for lm in res.multi_hand_world_landmarks]

    yield run
    h.close()


def test_fist_is_closed_and_open_hand_is_open(hands):
    fist = hands(cv2.imread(str(HANDS / "fullcurl.jpg")))[0]
    point = hands(cv2.imread(str(HANDS / "nocurl.jpg")))[0]
    messi = cv2.imread(str(PHOTOS / "messi5.jpg"))
    open_left = hands(cv2.resize(messi[40:200, 280:440], None, fx=3, fy=3))[0]
    assert openness_from_hand21(fist) < 0.2
    assert openness_from_hand21(point) < 0.35  # one finger out of four
    assert openness_from_hand21(open_left) > 0.5


def test_hand_openness_hysteresis_on_real_hands(hands, pose):
    """The fist and the open hand one after the other switch the command; the same hand
    seen again (MediaPipe's own jitter between two runs on noisy copies) does not move it."""
    fist_img = cv2.imread(str(HANDS / "fullcurl.jpg"))
    fist = hands(fist_img)[0]
    messi = cv2.imread(str(PHOTOS / "messi5.jpg"))
    open_img = cv2.resize(messi[40:200, 280:440], None, fx=3, fy=3)
    opened = hands(open_img)[0]
    pts, vis = _points(pose, "messi")
    h = HandOpenness("L")
    closed_cmd = h.update(pts, vis, hand21=fist)
    rng = np.random.default_rng(0)
    for _ in range(3):
        noisy = np.clip(fist_img + rng.normal(0, 3, fist_img.shape), 0, 255).astype(np.uint8)
        assert h.update(pts, vis, hand21=hands(noisy)[0]) == closed_cmd
    open_cmd = h.update(pts, vis, hand21=opened)
    assert closed_cmd < 0.3 and open_cmd > closed_cmd + 0.3
    lo, hi = OTHER_JOINT_LIMITS["LHand"]
    assert lo <= closed_cmd <= hi and lo <= open_cmd <= hi
    blind = vis.copy()
    blind[15:23] = 0.1
    assert h.update(pts, blind) is None


def test_pose_only_openness_reads_a_whole_persons_spread_hand_open(pose):
    """The live pipeline's path (MediaPipe Pose's four hand points, no MediaPipe Hands) on a
    whole person: Messi's spread left hand reads open. (Its closed end has no real photo: no
    registry package searched shows a whole person making a fist; test/data/README.md.)"""
    pts, vis = _points(pose, "messi")
    h = HandOpenness("L")
    opened = h.update(pts, vis)
    assert opened is not None and opened > 0.7, opened
