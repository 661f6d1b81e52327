"""Independent reference models of the club, sharing only the club spec with ``golf_env.dynamics``."""
