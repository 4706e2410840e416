"""Where the package's data lives: the source checkout, or a catkin install's share folder."""
from pathlib import Path

SOURCE_ROOT = Path(__file__).resolve().parents[2]


def package_root():
    """The folder holding statecharts/, config/ and launch/."""
    if (SOURCE_ROOT / "statecharts").is_dir():
        return SOURCE_ROOT
    try:
        import rospkg  # a catkin install: ask the ROS package path

        return Path(rospkg.RosPack().get_path("peppertrace"))
    except Exception:  # noqa: BLE001 - rospkg missing or package not on the path
        return SOURCE_ROOT


def statecharts_dir():
    return package_root() / "statecharts"


def demonstration_chart():
    """statecharts/demonstration.yaml: the chart DemonstrationModel is written for."""
    return statecharts_dir() / "demonstration.yaml"


def config_dir():
    return package_root() / "config"
