"""Section properties that vary along the shaft.

A property is a function of the shaft coordinate ``s`` (m, from the butt). It is given, in YAML or
in Python, as

* a number (constant along the shaft),
* ``{poly: [c0, c1, ..., c6]}``: ``c0 + c1*s + ... + c6*s**6`` (the paper uses sixth order),
* ``{table: [[s0, v0], [s1, v1], ...]}``: stations with strictly increasing ``s``, interpolated
  with a monotone (PCHIP) scheme, so a table never overshoots between its stations.

Values must be finite and strictly positive wherever the model samples them; a table must cover
the interval the model needs. Errors name the source file and the field.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.interpolate import PchipInterpolator

from golf_env.errors import ConfigError, brief


@dataclass(frozen=True)
class Property:
    """A positive scalar property along the shaft.

    Attributes
    ----------
    kind : {"constant", "poly", "table"}
    data : tuple
        ``(value,)`` for a constant, polynomial coefficients (ascending powers of ``s`` in m) for
        ``poly``, or ``((s, value), ...)`` for a table.
    """

    kind: str
    data: tuple
    _interp: Any = field(default=None, repr=False, compare=False)

    # ---- construction -------------------------------------------------------------------------
    @classmethod
    def constant(cls, value: float) -> "Property":
        return cls("constant", (float(value),))

    @classmethod
    def poly(cls, coeffs) -> "Property":
        return cls("poly", tuple(float(c) for c in coeffs))

    @classmethod
    def table(cls, stations) -> "Property":
        rows = tuple((float(s), float(v)) for s, v in stations)
        s = np.array([r[0] for r in rows])
        v = np.array([r[1] for r in rows])
        interp = PchipInterpolator(s, v, extrapolate=False) if len(rows) >= 2 else None
        return cls("table", rows, interp)

    @classmethod
    def parse(cls, raw, source: str, fieldname: str) -> "Property":
        """Build a property from its YAML form, validating shape and finiteness."""
        num = yaml_number(raw)
        if num is not None:
            if not np.isfinite(num):
                raise ConfigError(f"expected a finite number, got {brief(raw)}", source, fieldname)
            return cls.constant(num)
        if isinstance(raw, Property):
            return raw
        if isinstance(raw, dict) and len(raw) == 1 and "poly" in raw:
            coeffs = raw["poly"]
            if (not isinstance(coeffs, (list, tuple)) or not 1 <= len(coeffs) <= 7
                    or not all(_is_number(c) for c in coeffs)):
                raise ConfigError("poly expects a list of 1 to 7 finite numbers c0..c6 (powers of s in m)",
                                  source, fieldname + ".poly")
            return cls.poly([yaml_number(c) for c in coeffs])
        if isinstance(raw, dict) and len(raw) == 1 and "table" in raw:
            rows = raw["table"]
            if (not isinstance(rows, (list, tuple)) or len(rows) < 2
                    or not all(isinstance(r, (list, tuple)) and len(r) == 2 and all(_is_number(x) for x in r)
                               for r in rows)):
                raise ConfigError("table expects at least two [s, value] pairs of finite numbers",
                                  source, fieldname + ".table")
            rows = [[yaml_number(x) for x in r] for r in rows]
            s = np.array([r[0] for r in rows], dtype=float)
            if np.any(np.diff(s) <= 0):
                raise ConfigError(f"table stations s must be strictly increasing, got {s.tolist()}",
                                  source, fieldname + ".table")
            return cls.table(rows)
        raise ConfigError(f"expected a number, {{poly: [c0..c6]}} or {{table: [[s, v], ...]}}, got {brief(raw)}",
                          source, fieldname)

    # ---- evaluation ---------------------------------------------------------------------------
    def __call__(self, s) -> np.ndarray:
        """Value at shaft coordinate(s) ``s`` (m from the butt)."""
        s = np.asarray(s, dtype=float)
        if self.kind == "constant":
            return np.full_like(s, self.data[0])
        if self.kind == "poly":
            return np.polynomial.polynomial.polyval(s, np.array(self.data))
        return self._interp(s)

    @property
    def span(self) -> tuple[float, float]:
        """Interval of ``s`` on which the property is defined (tables only; else infinite)."""
        if self.kind == "table":
            return self.data[0][0], self.data[-1][0]
        return -np.inf, np.inf

    def check(self, s_lo: float, s_hi: float, source: str, fieldname: str, n: int = 201,
              allow_zero: bool = False, bounds: tuple | None = None) -> None:
        """Raise ConfigError unless the property is defined, finite and positive on [s_lo, s_hi] (and,
        with ``bounds = (lo, hi, unit)``, inside that physical range)."""
        lo, hi = self.span
        tol = 1e-9
        if lo > s_lo + tol or hi < s_hi - tol:
            raise ConfigError(f"table covers s in [{lo:g}, {hi:g}] m but the model needs [{s_lo:g}, {s_hi:g}] m "
                              "(s measured from the butt)", source, fieldname)
        s = np.linspace(s_lo, s_hi, n)
        v = self(np.clip(s, lo, hi))
        bad = ~np.isfinite(v) | ((v < 0) if allow_zero else (v <= 0))
        if np.any(bad):
            i = int(np.argmax(bad))
            need = "non-negative" if allow_zero else "positive"
            raise ConfigError(f"must be {need} along the shaft, but is {v[i]:g} at s = {s[i]:.4f} m",
                              source, fieldname)
        if bounds is not None:
            b_lo, b_hi, unit = bounds
            out = (v < b_lo) | (v > b_hi)
            if np.any(out):
                i = int(np.argmax(out))
                raise ConfigError(f"is {v[i]:g} {unit} at s = {s[i]:.4f} m, outside the range of golf shafts "
                                  f"[{b_lo:g}, {b_hi:g}] {unit}: check the value and its units", source, fieldname)

    def to_yaml(self):
        if self.kind == "constant":
            return self.data[0]
        if self.kind == "poly":
            return {"poly": list(self.data)}
        return {"table": [list(r) for r in self.data]}


def yaml_number(x):
    """A YAML scalar as a float, or None if it is not a number.

    PyYAML (YAML 1.1) reads exponents without a dot or sign, such as ``2.5e6``, as strings; those
    are numbers to a user and are accepted. Booleans and other strings are not numbers.
    """
    if isinstance(x, bool):
        return None
    if isinstance(x, (int, float)):
        return float(x)
    if isinstance(x, str):
        try:
            return float(x)
        except ValueError:
            return None
    return None


def _is_number(x) -> bool:
    v = yaml_number(x)
    return v is not None and bool(np.isfinite(v))


def check_mapping(d, allowed, source: str, prefix: str | None, what: str) -> None:
    """Raise ConfigError unless ``d`` is a mapping whose keys are all in ``allowed``."""
    if not isinstance(d, dict):
        raise ConfigError(f"expected a mapping of {what}", source, prefix)
    unknown = set(d) - set(allowed)
    if unknown:
        raise ConfigError(f"unknown field(s) {sorted(map(str, unknown))}; allowed: {sorted(allowed)}", source, prefix)


def number_field(d: dict, name: str, source: str, prefix: str, default=None) -> float:
    """A finite number from ``d[name]`` (required when ``default`` is None)."""
    if name not in d:
        if default is None:
            raise ConfigError("is required", source, f"{prefix}.{name}")
        return float(default)
    v = yaml_number(d[name])
    if v is None or not np.isfinite(v):
        raise ConfigError(f"expected a finite number, got {brief(d[name])}", source, f"{prefix}.{name}")
    return v


def text_field(value, source: str, fieldname: str, long: bool = False) -> str:
    """A name (one line of at most 200 characters) or, with ``long``, a description (at most 4000):
    a string, or a plain number written as text."""
    if isinstance(value, bool) or not isinstance(value, (str, int, float)):
        raise ConfigError(f"expected text, got {brief(value)}", source, fieldname)
    text = str(value)
    if long and len(text) > 4000:
        raise ConfigError("expected at most 4000 characters", source, fieldname)
    if not long and (len(text) > 200 or "\n" in text):
        raise ConfigError("expected one line of at most 200 characters", source, fieldname)
    return text
