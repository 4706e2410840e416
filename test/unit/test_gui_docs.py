"""The committed screenshot docs/gui.png (made by `make docs`, never by the tests)."""
import struct
from pathlib import Path

import cv2
import numpy as np

from peppertrace.apps.screenshot import WINDOW_SIZE

PNG = Path(__file__).resolve().parents[2] / "docs" / "gui.png"


def test_committed_screenshot_is_a_png_of_the_window():
    data = PNG.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{PNG} is not a PNG: run make docs"
    length, kind = struct.unpack(">I4s", data[8:16])
    assert kind == b"IHDR" and length == 13
    assert struct.unpack(">II", data[16:24]) == WINDOW_SIZE
    img = cv2.imread(str(PNG))
    assert img is not None and img.shape[:2] == WINDOW_SIZE[::-1]
    small = cv2.resize(img, (400, 245), interpolation=cv2.INTER_NEAREST)
    assert len(np.unique(small.reshape(-1, 3), axis=0)) > 500, "blank screenshot"
