"""PepperTrace: teach Pepper arm gestures by demonstration."""
__version__ = "0.1.0"
