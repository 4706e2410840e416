# catkin_python_setup() reads this file; keep it free of setuptools-only extras so it
# works both under catkin and under `pip install -e .` (pyproject.toml adds the rest).
from setuptools import find_packages, setup

setup(
    name="peppertrace",
    version="0.1.0",
    packages=find_packages("src"),
    package_dir={"": "src"},
    entry_points={"console_scripts": ["peppertrace = peppertrace.apps.cli:main"]},
)
