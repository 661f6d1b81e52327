"""Recorded swings: motion-capture markers (C3D, CSV) -> cleaned marker trajectories.

``markers``: the MarkerSet container, C3D (ezc3d, extra ``mocap``) and CSV readers/writers, units and
lab axes. ``cleaning``: the paper's pipeline steps that act on markers (label-swap repair, gap
patching, velocity-dependent zero-phase filtering, waggle trimming). ``synthetic``: a generator of
realistic captures from a known grip motion, for tests and examples.
"""

from golf_env.mocap.markers import MarkerSet, read_c3d, read_marker_csv, read_markers, write_c3d, write_marker_csv

__all__ = ["MarkerSet", "read_c3d", "read_marker_csv", "read_markers", "write_c3d", "write_marker_csv"]
