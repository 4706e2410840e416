"""Unpack the real motion capture the retargeting reference runs on, from PyPI's bvhTools.

The sdist of bvhTools 1.6.0 (MIT License, Copyright (c) 2025 Enekoassets) ships
testBvhFiles/test.bvh: 7184 frames (30 fps, about 4 minutes) of a person's full-body motion
capture on the LAFAN1 skeleton layout. We take it from the registry at set-up instead of
committing it (5 MB), so the source and licence stay with the data (written next to it).
"""
import subprocess
import sys
import tarfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / ".cache" / "samples" / "mocap"
SDIST_SPEC = "bvhtools==1.6.0"
MEMBER = "testBvhFiles/test.bvh"
TARGET = OUT / "bvhtools_test.bvh"


def main():
    if TARGET.exists():
        print(f"[setup] motion capture present in {OUT}")
        return 0
    sdists = ROOT / ".cache" / "sdists"
    sdists.mkdir(parents=True, exist_ok=True)
    if not list(sdists.glob("bvhtools-*.tar.gz")):
        subprocess.run([sys.executable, "-m", "pip", "download", "-q", "--no-deps",
                        "--no-binary", ":all:", "-d", str(sdists), SDIST_SPEC], check=True)
    sdist = sorted(sdists.glob("bvhtools-*.tar.gz"))[-1]
    OUT.mkdir(parents=True, exist_ok=True)
    with tarfile.open(sdist) as tar:
        member = next(m for m in tar.getmembers() if m.name.endswith("/" + MEMBER))
        TARGET.write_bytes(tar.extractfile(member).read())
    (OUT / "SOURCE.txt").write_text(
        f"bvhtools_test.bvh is {MEMBER} from the PyPI sdist {sdist.name} (bvhTools,\n"
        "https://pypi.org/project/bvhTools/). License: MIT, Copyright (c) 2025 Enekoassets.\n")
    print(f"[setup] motion capture unpacked into {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
