"""The PyQt5 demonstration GUI."""
