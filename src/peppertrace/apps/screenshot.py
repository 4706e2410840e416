"""`python -m peppertrace.apps.screenshot OUT.png`: the window with sample data, as a PNG.

`make docs` runs it to refresh docs/gui.png. No master is needed: the real window is given
an OfflineBridge and fed what the real parts make (see peppertrace.apps.gui_sample). Qt runs
offscreen unless QT_QPA_PLATFORM says otherwise.
"""
import argparse
import os
import sys
import tempfile
import time

WINDOW_SIZE = (1600, 980)
HISTORY_S = 6.0
REPORT_WAIT_S = 60.0


def render(out, size=WINDOW_SIZE, photo=None):
    """Draw the window with the sample data and save it to `out`; returns the QImage."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PyQt5.QtWidgets import QApplication

    from peppertrace.apps import gui_sample as sample
    from peppertrace.gui.config import check
    from peppertrace.gui.main_window import MainWindow

    app = QApplication.instance() or QApplication(sys.argv[:1])
    with tempfile.TemporaryDirectory(prefix="peppertrace-shot-") as data_dir:
        config = check({"plot_window_s": HISTORY_S, "window_size": list(size),
                        "data_dir": "~/peppertrace_demos", "robot_ip": "sim"})
        bridge = sample.OfflineBridge(config)
        window = MainWindow(config, bridge)
        try:
            window.resize(*size)
            window.show()
            state, logs = sample.chart_session()
            bridge.state_received.emit(state)
            bridge.demos_received.emit(sample.write_demo_bags(data_dir))
            bridge.skeletal_status_received.emit(sample.STATUS)
            for line in logs:
                bridge.log_received.emit(line)
            bridge.put_frame(sample.feed_image(photo or sample.PHOTO))
            window.library.select("wave_hello/demo_2")
            # The details panel measures the recording with `peppertrace report`: wait.
            deadline = time.monotonic() + REPORT_WAIT_S
            while window.details.figures is None and time.monotonic() < deadline:
                app.processEvents()
                time.sleep(0.02)
            sample.fill_history(bridge, HISTORY_S)
            for _ in range(5):  # layout, then a few redraws of the timer's kind
                app.processEvents()
                window.redraw()
                time.sleep(0.02)
            app.processEvents()
            shot = window.grab().toImage()
        finally:
            window.shutdown()
            window.close()
            window.deleteLater()
            app.processEvents()
    if not shot.save(str(out), "PNG"):
        raise OSError(f"cannot write {out}: check that its folder exists and is writable")
    return shot


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", help="PNG file to write (e.g. docs/gui.png)")
    args = parser.parse_args(argv)
    folder = os.path.dirname(os.path.abspath(args.out))
    if not os.path.isdir(folder):
        print(f"screenshot: cannot write {args.out}: the folder {folder} does not exist",
              file=sys.stderr)
        return 1
    try:
        shot = render(args.out)
    except (OSError, RuntimeError) as exc:
        print(f"screenshot: {exc}", file=sys.stderr)
        return 1
    print(f"wrote {args.out} ({shot.width()}x{shot.height()})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
