"""Builds and runs the demonstration GUI inside an already initialised rospy node
(the ROS side is the window's bridge, gui/ros_bridge.py)."""
import os
import signal
import sys

from PyQt5.QtCore import QMetaObject, Qt, QTimer
from PyQt5.QtWidgets import QApplication

from peppertrace.gui.main_window import MainWindow
from peppertrace.gui.ros_bridge import RosBridge


def create_window(config):
    """The window and its ROS bridge (subscriptions start now)."""
    return MainWindow(config, RosBridge(config))


def ask_for_demos_once(window, wait_s=10.0):
    """Send LIST_DEMOS when the recorder's first state shows it is up (and allows it).

    The state can arrive before the recorder has connected to our commands publisher, and
    a command published then is lost: wait (up to `wait_s`) for a subscriber first.
    """
    poll = QTimer(window)
    poll.setInterval(100)
    tries = {"left": int(wait_s * 10)}

    def try_send():
        tries["left"] -= 1
        if window.bridge.has_subscribers() or tries["left"] <= 0:
            poll.stop()
            window.send("LIST_DEMOS")

    def first_state(_text):
        window.bridge.state_received.disconnect(first_state)
        if window.state.received and window.state.refusal("LIST_DEMOS") is None:
            poll.timeout.connect(try_send)
            poll.start()
    window.bridge.state_received.connect(first_state)
    return poll


def ask_for_state(window, every_s=1.0):
    """Send STATE each `every_s` until the recorder's state has come.

    The state is latched, so it normally comes unasked; this covers a recorder that was not
    there yet or a message lost on the way. The recorder answers with its state and log
    history, latched again.
    """
    timer = QTimer(window)
    timer.setInterval(int(every_s * 1000))

    def check():
        if window.state.received:
            timer.stop()
        else:
            window.send("STATE")
    timer.timeout.connect(check)
    timer.start()
    return timer


def forget_cv2_qt_plugins(environ=os.environ):
    """Undo what importing opencv-python (via the ROS bridge) does to Qt's environment.

    Its cv2/config-3.py points QT_QPA_PLATFORM_PLUGIN_PATH at cv2's own Qt plugins, which do
    not load in PyQt5's Qt: on a real display the window aborts before it opens.
    """
    for key in ("QT_QPA_PLATFORM_PLUGIN_PATH", "QT_QPA_FONTDIR"):
        if f"{os.sep}cv2{os.sep}" in environ.get(key, ""):
            del environ[key]


def run(config, unit_test=False, step_s=1.0, report=""):
    """Show the window until it is closed, Ctrl+C or ROS shutdown; returns an exit code.
    `report`: a file path to keep gui/report.py's JSON of the window in (empty: none)."""
    forget_cv2_qt_plugins()
    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setApplicationName("PepperTrace")
    window = create_window(config)
    window.show()
    window.bridge.loginfo(f"Sub to: {config['gui_system_logs_topic']}")
    window.bridge.loginfo(f"Performing Unit Test: {unit_test}")
    result = {"code": 0}

    def quit_app(*_):
        # From a signal handler or a rospy thread: let the Qt thread do the quitting.
        QMetaObject.invokeMethod(app, "quit", Qt.QueuedConnection)

    signal.signal(signal.SIGINT, quit_app)
    signal.signal(signal.SIGTERM, quit_app)
    window.bridge.on_shutdown(quit_app)
    # Python runs signal handlers only between byte codes: wake it up now and then.
    wake = QTimer()
    wake.timeout.connect(lambda: None)
    wake.start(200)

    if unit_test:
        from peppertrace.gui.self_test import SelfTest

        test = SelfTest(window, step_s=step_s)

        def done(ok):
            result["code"] = 0 if ok else 1
            app.quit()
        test.finished.connect(done)
        QTimer.singleShot(int(step_s * 1000), test.start)
    else:
        ask_for_demos_once(window)
        ask_for_state(window)
    if report:
        from peppertrace.gui.report import write_reports

        write_reports(window, report)

    app.exec_()
    wake.stop()
    window.shutdown()
    window.close()
    window.deleteLater()
    app.processEvents()
    return result["code"]
