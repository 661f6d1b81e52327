"""Exceptions shared by every golf_env module.

``ConfigError`` is raised for bad input (a club YAML, a motion CSV, a robot profile): its message
names the file, the field and what was expected. ``SimulationError`` is raised when an integration
diverges; it never returns NaN.
"""

from __future__ import annotations

import numpy as np


def brief(value, limit: int = 60) -> str:
    """A value as it should appear in an error message: Python's repr of plain numbers (never
    ``np.float64(...)``), shortened to ``limit`` characters (a field may hold a huge list)."""
    if isinstance(value, np.generic):
        value = value.item()
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 4] + " ..."


class GolfEnvError(Exception):
    """Base class of golf_env errors."""


class ConfigError(GolfEnvError, ValueError):
    """Invalid input data.

    Parameters
    ----------
    message : str
        What is wrong and what was expected.
    source : str, optional
        The file (or ``"<dict>"``/``"<catalog:NAME>"``) the data came from.
    field : str, optional
        Dotted path of the offending field, e.g. ``"shaft.EI"``.
    """

    def __init__(self, message: str, source: str | None = None, field: str | None = None):
        self.source = source
        self.field = field
        where = []
        if source:
            where.append(str(source))
        if field:
            where.append(f"field '{field}'")
        prefix = ": ".join(where)
        super().__init__(f"{prefix}: {message}" if prefix else message)


class SimulationError(GolfEnvError, RuntimeError):
    """The integration diverged or produced non-finite values.

    Attributes
    ----------
    time : float
        Simulation time (s) at which the failure was detected.
    state_norm : float
        Norm of the state vector at that time (inf or nan when non-finite).
    """

    def __init__(self, message: str, time: float = float("nan"), state_norm: float = float("nan")):
        self.time = time
        self.state_norm = state_norm
        where = f" (t = {time:.6f} s, |state| = {state_norm:.3e})" if time == time else ""
        super().__init__(message + where)
