"""Install MediaPipe's lite and heavy pose landmark models next to the full one.

mediapipe 0.10.21 ships only the full model in its wheel; model_complexity 0 and 2 would
try to download theirs at run time, which fails offline. The npm package @mediapipe/pose
carries both, byte-identical to Google's release. We check each file's sha256 because
mediapipe itself only tests that the file exists.
"""
import hashlib
import os
import shutil
import subprocess
import sys
import tarfile
from pathlib import Path

NPM_PACKAGE = "@mediapipe/pose@0.5.1675469404"
MODELS = {
    "pose_landmark_lite.tflite": "f17bfbecadb61c3be1baa8b8d851cc6619c870a87167b32848ad20db306b9d61",
    "pose_landmark_heavy.tflite": "59e42d71bcd44cbdbabc419f0ff76686595fd265419566bd4009ef703ea8e1fe",
}
CACHE = Path(__file__).resolve().parent.parent / ".cache" / "npm"


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def main():
    import mediapipe

    target = Path(mediapipe.__file__).parent / "modules" / "pose_landmark"
    missing = [n for n, s in MODELS.items() if not (target / n).exists() or sha256(target / n) != s]
    if not missing:
        print("[setup] MediaPipe lite and heavy models present")
        return 0
    if shutil.which("npm") is None:
        print(f"[setup] npm not found: skipped {', '.join(missing)}. Model complexity 0 (lite) and "
              f"2 (heavy) need them; install npm (apt-get install npm) and run 'make setup' again.")
        return 1
    CACHE.mkdir(parents=True, exist_ok=True)
    tarballs = list(CACHE.glob("mediapipe-pose-*.tgz"))
    if not tarballs:
        subprocess.run(["npm", "pack", NPM_PACKAGE, "--silent"], cwd=CACHE, check=True,
                       stdout=subprocess.DEVNULL)
        tarballs = list(CACHE.glob("mediapipe-pose-*.tgz"))
    with tarfile.open(tarballs[0]) as tar:
        for name in missing:
            member = tar.getmember(f"package/{name}")
            data = tar.extractfile(member).read()
            digest = hashlib.sha256(data).hexdigest()
            if digest != MODELS[name]:
                print(f"[setup] {name} from {NPM_PACKAGE} has sha256 {digest}, expected "
                      f"{MODELS[name]}: not installed")
                return 1
            out = target / name
            out.write_bytes(data)
            os.chmod(out, 0o644)
            print(f"[setup] installed {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
