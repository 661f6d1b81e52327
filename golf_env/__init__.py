"""golf_env: a fast, validated simulator of a flexible golf club.

Light on import: heavy optional packages are imported by the modules that need them.
"""

__version__ = "0.1.0"

from golf_env.errors import ConfigError, GolfEnvError, SimulationError  # noqa: E402

__all__ = ["ConfigError", "GolfEnvError", "SimulationError", "__version__"]
