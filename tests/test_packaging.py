"""The wheel carries every package and the robot profiles."""

import tomllib
from pathlib import Path

ROOT = Path(__file__).parent.parent


def test_every_subpackage_is_listed_for_the_wheel():
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(cfg["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "golf_env").rglob("__init__.py")}
    assert found <= listed
    assert cfg["package-dir"]["golf_env.robot_profiles"] == "robot_profiles"
    assert "*.yaml" in cfg["package-data"]["golf_env.robot_profiles"]


def test_profiles_are_found_through_the_package():
    from golf_env.robots.profile import list_profiles, profiles_dir

    assert (profiles_dir() / "README.md").is_file()
    assert len(list_profiles()) >= 7
