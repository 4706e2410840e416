"""The PyQt5 demonstration GUI."""
import os

# PyQt6 is installed too (Debian); pyqtgraph would pick it when imported first. Set here,
# before any module of this package imports pyqtgraph.
os.environ.setdefault("PYQTGRAPH_QT_LIB", "PyQt5")
