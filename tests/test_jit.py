"""The compiled kernels' on-disk cache is stamped with the whole package's sources (golf_env.jit): an
edit of a module a kernel calls into (the exact head, for the integrator) recompiles the kernel."""

import os

from golf_env.dynamics import integrator
from golf_env.dynamics import exact_head
from golf_env.jit import package_stamp, source_digest


def _touch(path, dt_ns):
    st = os.stat(path)
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + dt_ns))


def test_the_digest_follows_every_source_file(tmp_path):
    (tmp_path / "a.py").write_text("x = 1\n")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "b.py").write_text("y = 2\n")
    (tmp_path / "notes.txt").write_text("not source\n")
    d0 = source_digest(str(tmp_path))
    assert source_digest(str(tmp_path)) == d0  # deterministic
    (tmp_path / "notes.txt").write_text("still not source\n")
    assert source_digest(str(tmp_path)) == d0
    _touch(tmp_path / "sub" / "b.py", 10**9)  # a file deeper down edited (a later mtime)
    d1 = source_digest(str(tmp_path))
    assert d1 != d0
    (tmp_path / "a.py").write_text("x = 10\n")  # a size change
    assert source_digest(str(tmp_path)) not in (d0, d1)


def test_the_integrator_and_the_exact_head_are_stamped_with_the_package():
    """Both kernels carry the package's stamp, not their own file's alone (numba's default), so an edit of
    exact_head.py invalidates the integrator's cached machine code that compiled the head in."""
    for fn in (integrator.integrate_serial, exact_head.exact_head_accel):
        locator = fn._cache._impl.locator
        assert type(locator).__name__.startswith("GolfEnv")
        stamp = locator.get_source_stamp()
        assert stamp[0] == "golf_env" and stamp[1] == package_stamp()
    assert package_stamp() == source_digest(os.path.dirname(os.path.dirname(exact_head.__file__)))
