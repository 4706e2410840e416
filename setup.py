# catkin_python_setup() reads this file; keep it free of setuptools-only extras so it
# works both under catkin and under `pip install -e .` (pyproject.toml adds the rest).
from setuptools import setup

setup(
    name="peppertrace",
    version="0.1.0",
    packages=[
        "peppertrace",
        "peppertrace.core",
        "peppertrace.core.statechart",
        "peppertrace.ros",
        "peppertrace.gui",
        "peppertrace.bench",
    ],
    package_dir={"": "src"},
    entry_points={"console_scripts": ["peppertrace = peppertrace.cli:main"]},
)
