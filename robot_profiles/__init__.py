"""Shipped swing-robot profiles (YAML data files; see README.md). Installed as golf_env.robot_profiles."""
