"""Seeing a swing (layer 7, beside ``envs`` and ``evaluation``; nothing below imports it).

* ``scene``: the drawable club (shaft stations and radii, a driver-shaped head mesh with its face)
  and its pose over time from a ``SwingResult`` or a live ``ClubPhysics`` (numpy only);
* ``render``: headless ``rgb_array`` frames and videos (VTK off-screen; extra ``viz``);
* ``meshcat``: the live / replay viewer and the server it owns on 127.0.0.1 (extra ``viz``);
* ``html``: a standalone animated page of a swing (meshcat's static HTML);
* ``plots``: deflection, loft and droop, head speed, grip loads and the impact report (matplotlib).

Nothing heavy is imported by ``import golf_env.viz``; each module imports its library when used.
"""
