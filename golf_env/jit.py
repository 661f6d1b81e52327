"""numba for golf_env's compiled kernels, with an on-disk cache that any change to the package's
sources invalidates.

numba stamps a cached function with the modification time and size of *its own* source file only.
The club integrator's kernel (``dynamics.integrator``) compiles in the functions it calls from other
modules (the exact head, the drive, the linear algebra), so after an edit of ``exact_head.py`` alone
it went on loading its cached machine code with the old head in it (measured: a faster head that
made no batch faster until the caches were deleted). Every golf_env kernel therefore gets a cache
locator whose stamp is that of the whole package: the name, modification time and size of every
``.py`` file under ``golf_env`` (hashed once per process). An edit anywhere recompiles the kernels on
their next use; an unchanged install loads them as before.

Modules import numba as ``from golf_env.jit import numba`` (an ImportError without numba, as
``import numba`` gives); the locators go in front of numba's own (``install``) before any kernel is
decorated. numba's locator classes are its internal API (``numba.core.caching``; the names of 0.68 and the
older underscored ones): where they are missing, numba's own per-file stamps stay in use.
"""

from __future__ import annotations

import hashlib
import os

import numba

__all__ = ["numba", "package_stamp", "source_digest"]

_ROOT = os.path.dirname(os.path.abspath(__file__))
_STAMP: list[str] = []
_LOCATORS: list = []  # the locator classes install() put in front of numba's


def source_digest(root: str) -> str:
    """A digest of (path, modification time, size) of every ``.py`` file under the folder root."""
    entries = []
    for dirpath, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        for name in files:
            if name.endswith(".py"):
                path = os.path.join(dirpath, name)
                st = os.stat(path)
                entries.append(f"{os.path.relpath(path, root)}:{st.st_mtime_ns}:{st.st_size};")
    return hashlib.sha256("".join(sorted(entries)).encode()).hexdigest()


def package_stamp() -> str:
    """``source_digest`` of the golf_env package, computed once per process."""
    if not _STAMP:
        _STAMP.append(source_digest(_ROOT))
    return _STAMP[0]


def _in_package(py_file: str) -> bool:
    return os.path.abspath(py_file).startswith(_ROOT + os.sep)


def _package_locator(base):
    """A subclass of numba's locator ``base`` for golf_env's files, stamped with ``package_stamp``."""

    class Locator(base):
        def get_source_stamp(self):
            return ("golf_env", package_stamp(), super().get_source_stamp())

        @classmethod
        def from_function(cls, py_func, py_file):
            return super().from_function(py_func, py_file) if _in_package(py_file) else None

    Locator.__name__ = Locator.__qualname__ = f"GolfEnv{base.__name__}"
    return Locator


def install() -> bool:
    """Put the package-stamped locators in front of numba's (once); False where numba's internals
    differ and its own locators stay."""
    if _LOCATORS:
        return True
    from numba.core import caching

    names = vars(caching)

    def pick(name):  # numba 0.68's names; older releases have them with a leading underscore
        return names[name] if name in names else names["_" + name]

    try:
        impl, user, tree = (pick(n) for n in ("CacheImpl", "UserProvidedCacheLocator", "InTreeCacheLocator"))
    except KeyError:  # pragma: no cover
        return False
    _LOCATORS.extend(_package_locator(b) for b in (user, tree))
    impl._locator_classes = list(_LOCATORS) + list(impl._locator_classes)
    return True

install()
