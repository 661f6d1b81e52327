"""A swing as one self-contained, animated HTML page (meshcat's static HTML with its animation), viewable
offline in any browser: drag to orbit, the panel's Animations folder plays, pauses and scrubs.

The page also answers to its address: ``swing.html#t=0.25`` shows the club paused at swing time
0.25 s (the result's own clock), ``#t=impact`` at the strike; without it the animation plays. Its
script sets ``window.golfReady`` once the animation is loaded and offers ``golfSeek(t)``.
"""

from __future__ import annotations

import html as html_escape
import json

from golf_env.viz.meshcat import MeshcatServer, Viewer
from golf_env.viz.scene import club_geometry, swing_pose

#: the page's script: seek the animation to the address's #t= (swing time, s) or play it
_SEEK = """
<script>
(function () {
  var clock = %(clock)s;
  function target() {
    var m = /t=([^&]+)/.exec(location.hash);
    if (!m) { return null; }
    var t = m[1] === "impact" ? clock.impact : parseFloat(m[1]);
    return isFinite(t) ? t : null;
  }
  function seek(t) {
    var a = (t - clock.t0) * clock.slowdown;
    viewer.animator.pause();
    viewer.animator.seek(a);
    viewer.animator.display_progress(a);
  }
  window.golfSeek = seek;
  window.addEventListener("hashchange", function () { var t = target(); if (t !== null) { seek(t); } });
  (function ready() {  // the scene's commands load asynchronously: wait for the animation
    if (viewer.animator.actions.length === 0) { setTimeout(ready, 50); return; }
    var t = target();
    if (t !== null) { seek(t); }
    window.golfReady = true;
  })();
})();
</script>
"""

_CAPTION = ('<div id="golf-caption" style="position:fixed;left:12px;bottom:10px;font:14px sans-serif;'
            'color:#222;background:rgba(255,255,255,0.7);padding:4px 8px;border-radius:4px">%s</div>')


def swing_html(result, fps: float = 60.0, slowdown: float = 10.0, exaggerate: float = 1.0, window=None,
               impact_time: float | None = None, caption: str = "", server: MeshcatServer | None = None) -> str:
    """The page of a ``SwingResult``: its nodes nearest a playback at ``fps`` slowed ``slowdown`` times
    (within ``window`` (t0, t1) s when given), the deformation magnified ``exaggerate`` times.
    ``impact_time`` (s) is where ``#t=impact`` goes; ``caption`` a line drawn on the page."""
    geometry = club_geometry(result.model)
    pose = swing_pose(result, geometry, fps=fps, slowdown=slowdown, exaggerate=exaggerate, window=window)
    with Viewer(geometry, server=server) as viewer:
        viewer.animate(pose, fps=fps, play=True)
        page = viewer.static_html()
    clock = {"t0": float(pose.t[0]), "slowdown": float(slowdown),
             "impact": float(pose.t[-1] if impact_time is None else impact_time)}
    extra = _SEEK % {"clock": json.dumps(clock)}
    if caption:
        extra = _CAPTION % html_escape.escape(caption) + extra
    head, sep, tail = page.rpartition("</body>")
    if not sep:
        raise RuntimeError("meshcat's static page has no </body>")
    title = f"<title>{html_escape.escape(caption or 'golf_env swing')}</title>"
    return (head + extra + sep + tail).replace("<title>MeshCat</title>", title, 1)
