"""Unpack the built-in sample: a real person moving his arms, from PyPI's pose2sim.

Pose2Sim's Demo_SinglePerson (BSD-3-Clause, Copyright (c) David Pagnon) holds four
calibrated 60 fps views of a man raising and swinging his arms. We take the videos from
the registry's wheel instead of committing them, so the repository stays small and the
source and licence stay with the data (both are written next to it).
"""
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / ".cache" / "samples" / "pose2sim"
WHEEL_SPEC = "pose2sim==0.10.49"
WANTED = ("Demo_SinglePerson/videos/", "Demo_SinglePerson/calibration/")


def main():
    if (SAMPLES / "videos" / "cam01.mp4").exists():
        print(f"[setup] sample recording present in {SAMPLES}")
        return 0
    wheels = ROOT / ".cache" / "wheels"
    wheels.mkdir(parents=True, exist_ok=True)
    if not list(wheels.glob("pose2sim-*.whl")):
        subprocess.run([sys.executable, "-m", "pip", "download", "-q", "--no-deps", "-d",
                        str(wheels), WHEEL_SPEC], check=True)
    wheel = sorted(wheels.glob("pose2sim-*.whl"))[-1]
    SAMPLES.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(wheel) as z:
        for name in z.namelist():
            for wanted in WANTED:
                i = name.find(wanted)
                if i >= 0 and not name.endswith("/"):
                    rel = name[i + len("Demo_SinglePerson/"):]
                    out = SAMPLES / rel
                    out.parent.mkdir(parents=True, exist_ok=True)
                    out.write_bytes(z.read(name))
    (SAMPLES / "SOURCE.txt").write_text(
        f"From the PyPI wheel {wheel.name} (Pose2Sim, https://pypi.org/project/pose2sim/),\n"
        "folder Pose2Sim/Demo_SinglePerson. License: BSD-3-Clause, Copyright (c) 2021 David Pagnon.\n")
    print(f"[setup] sample recording unpacked into {SAMPLES}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
