"""The viewer's numbers and pictures: the drawn club is the model's club (a straight shaft when the
deformation is zeroed, the bent one ending at the head's tip point), the head mesh has a flat face at
the club's loft, headless frames are deterministic and show the head moving, the meshcat server is
owned, bound to 127.0.0.1 and gone after close, and the standalone page draws the club in a real
browser (headless Chromium) differently at two animation times."""

import base64
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from golf_env.impact import deformation_series, find_impact
from golf_env.simulate import simulate
from golf_env.viz.scene import HEAD_SEMI_AXES, club_geometry, frame_times, swing_pose


@pytest.fixture(scope="module")
def swing():
    result = simulate("driver-S", "default", full_history=True)
    return result, find_impact(result), club_geometry(result.model)


def _perpendicular(points, a, b):
    """Distances (n,) of points from the line through a and b."""
    u = (b - a) / np.linalg.norm(b - a)
    d = points - a
    return np.linalg.norm(d - np.outer(d @ u, u), axis=1)


# ---- scene -------------------------------------------------------------------------------------------
def test_rigid_drawing_is_a_straight_shaft_of_the_club_length(swing):
    result, _, g = swing
    pose = swing_pose(result, g, exaggerate=0.0)
    L = result.club.shaft.length
    for i in (0, len(pose) // 2, len(pose) - 1):
        p = pose.shaft[i]
        assert _perpendicular(p, p[0], p[-1]).max() < 1e-12
        assert np.linalg.norm(p[-1] - p[0]) == pytest.approx(L, abs=1e-12)
        # undeformed: the head's frame is the club's own R_WC R_CH
        assert np.allclose(pose.head_R[i], result.kin.R[i] @ result.model.raw["R_CH"], atol=1e-12)


def test_drawn_shaft_ends_at_the_heads_tip_point_and_exaggeration_scales_the_bend(swing):
    result, _, g = swing
    true, big = swing_pose(result, g), swing_pose(result, g, exaggerate=3.0)
    tip, _ = result.head_point(np.zeros(3))
    assert np.abs(true.head_origin - tip).max() < 1e-12  # the second-order tip, foreshortening included
    assert np.abs(true.face_center - result.face_center[0]).max() < 2e-4  # the integrator's face track
    # lateral deflection is linear in the modal coordinates: 3x the deformation bends 3x as far
    x_C = result.kin.R[:, :, 0]
    for i in np.linspace(0, len(true) - 1, 6).astype(int):
        rigid = result.kin.position[i] + np.outer(g.stations, x_C[i])
        d1, d3 = true.shaft[i] - rigid, big.shaft[i] - rigid
        lat1, lat3 = d1 - np.outer(d1 @ x_C[i], x_C[i]), d3 - np.outer(d3 @ x_C[i], x_C[i])
        assert np.abs(lat3 - 3.0 * lat1).max() < 1e-12
    lead = np.abs(result.tip_deflection[:, 1]).max()
    assert lead > 0.05  # the default downswing lags the head several cm: the test sees a real bend
    with pytest.raises(ValueError, match="exaggerate"):
        swing_pose(result, g, exaggerate=-1.0)


def test_head_mesh_has_a_flat_face_at_the_clubs_loft_and_a_drivers_volume(swing):
    result, _, g = swing
    head = result.club.head
    m = g.head
    n, f = head.face_normal, head.face_center
    assert np.abs((m.face - f) @ n - 5e-4).max() < 1e-12  # the face outline lies on the face plane
    assert ((m.vertices - f) @ n).max() < 1e-12  # nothing of the body in front of the face
    on_face = np.abs((m.vertices - f) @ n) < 1e-12
    assert on_face.sum() > 20
    # enclosed volume (divergence theorem over the closed triangle mesh) of the cut ellipsoid
    v = m.vertices[m.triangles]
    vol = abs(np.einsum("ni,ni->n", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum()) / 6.0
    full = 4.0 / 3.0 * np.pi * np.prod(HEAD_SEMI_AXES)
    assert full == pytest.approx(460e-6, rel=0.01)  # the rules' 460 cm^3
    assert 0.75 * full < vol < full
    # the face's loft as drawn: the angle of the face's normal above the horizontal at square address
    assert np.degrees(np.arcsin(n[2])) == pytest.approx(head.loft_deg, abs=1e-9)


def test_frames_follow_the_playback_clock(swing):
    result, _, _ = swing
    idx = frame_times(result.t, fps=30.0, slowdown=10.0)
    assert idx[0] == 0 and idx[-1] == len(result.t) - 1
    gaps = np.diff(result.t[idx])[:-1]
    assert np.all(np.abs(gaps - 1.0 / 300.0) <= result.dt + 1e-12)  # nearest nodes of a 300 Hz clock


def test_deformation_series_are_the_impact_reports_angles(swing):
    result, report, _ = swing
    d = deformation_series(result.tip_rotation, result.tip_deflection)
    t = report["time_s"]
    for key in ("loft_change_deg", "droop_deg", "closure_deg"):
        assert np.interp(t, result.t, d[key]) == pytest.approx(report[key], abs=0.02), key
    for key in ("lead_deflection_m", "toe_down_deflection_m"):
        assert np.interp(t, result.t, d[key]) == pytest.approx(report[key], abs=2e-4), key


# ---- headless frames ---------------------------------------------------------------------------------
render = pytest.importorskip("golf_env.viz.render")


def _mask(image, background):
    return np.any(np.abs(image.astype(int) - np.array(background) * 255) > 12, axis=-1)


def test_rgb_array_frames_are_deterministic_and_the_head_moves(swing):
    result, report, g = swing
    i = int(np.searchsorted(result.t, report["time_s"])) - 1
    pose = swing_pose(result, g)
    bg = render.COLOURS["background"]
    with render.Renderer(g, 320, 240, camera="face-on", parts=("head",)) as r:
        a, b = r.render(pose, i - 20), r.render(pose, i)
        again = r.render(pose, i - 20)
    assert a.shape == (240, 320, 3) and a.dtype == np.uint8
    assert np.array_equal(a, again)
    with render.Renderer(g, 320, 240, camera="face-on", parts=("head",)) as r:
        assert np.array_equal(r.render(pose, i - 20), a)  # a fresh renderer draws the same pixels
    ma, mb = _mask(a, bg), _mask(b, bg)
    assert ma.sum() > 10 and mb.sum() > 10
    ya, xa = np.argwhere(ma).mean(0)
    yb, xb = np.argwhere(mb).mean(0)
    # 20 ms before impact the head is ~0.8 m away along its arc: tens of pixels at this scale
    moved = np.hypot(xb - xa, yb - ya)
    travelled = np.linalg.norm(pose.head_origin[i] - pose.head_origin[i - 20])
    assert travelled > 0.5 and moved > 20


def test_zero_deflection_draws_a_straight_shaft(swing):
    result, _, g = swing
    i = int(np.argmin(result.tip_deflection[:, 1]))  # the largest lag of the downswing
    bg = render.COLOURS["background"]
    residual = {}
    for k in (0.0, 1.0):
        pose = swing_pose(result, g, exaggerate=k)
        with render.Renderer(g, 480, 360, camera="face-on", parts=("grip", "shaft"), trail=False) as r:
            img = r.render(pose, i)
        yx = np.argwhere(_mask(img, bg)).astype(float)
        assert len(yx) > 100
        c = yx.mean(0)
        _, _, vt = np.linalg.svd(yx - c, full_matrices=False)
        residual[k] = np.abs((yx - c) @ vt[1]).max()  # pixels' distance from their best straight line
    assert residual[0.0] < 2.5  # a straight tube 2-3 px wide
    assert residual[1.0] > 2.0 * residual[0.0]  # the true bend (several cm) is visible


def test_renderer_refuses_bad_input(swing):
    result, _, g = swing
    from golf_env.errors import ConfigError

    with pytest.raises(ConfigError, match="camera"):
        render.Renderer(g, camera="overhead")
    with pytest.raises(ConfigError, match="parts"):
        render.Renderer(g, parts=("club",))
    pose = swing_pose(result, g).frame(0)
    pose.shaft[0, 3] = np.nan
    with render.Renderer(g, 64, 48) as r, pytest.raises(ValueError, match="non-finite"):
        r.render(pose)


# ---- meshcat -----------------------------------------------------------------------------------------
def _listening(port: int) -> set:
    """Local addresses (hex, as /proc/net/tcp writes them) listening on ``port``."""
    out = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        if not os.path.exists(table):
            continue
        for line in Path(table).read_text().splitlines()[1:]:
            cols = line.split()
            addr, hexport = cols[1].rsplit(":", 1)
            if int(hexport, 16) == port and cols[3] == "0A":
                out.add(addr)
    return out


@pytest.fixture(scope="module")
def meshcat_server():
    pytest.importorskip("meshcat")
    from golf_env.viz.meshcat import MeshcatServer

    server = MeshcatServer()
    yield server
    server.close()
    assert server.proc.poll() is not None


def _commands(page: str):
    import umsgpack

    for blob in re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", page):
        yield umsgpack.unpackb(base64.b64decode(blob))


def test_meshcat_server_listens_on_loopback_only(meshcat_server):
    if not os.path.exists("/proc/net/tcp"):
        pytest.skip("needs Linux's /proc/net/tcp")
    for port in (meshcat_server.zmq_port, meshcat_server.web_port):
        assert _listening(port) == {"0100007F"}, port  # 127.0.0.1, not 0.0.0.0 or ::


def test_viewer_replays_a_swing_as_one_animation(swing, meshcat_server):
    from golf_env.viz.meshcat import Viewer

    result, _, g = swing
    pose = swing_pose(result, g, fps=30.0, slowdown=5.0)
    with Viewer(g, server=meshcat_server) as viewer:
        viewer.show(pose, 0)
        viewer.animate(pose, fps=30.0)
        page = viewer.static_html()
    assert meshcat_server.proc.poll() is None  # a server of the caller's outlives the viewer
    cmds = list(_commands(page))
    anim = [c for c in cmds if c["type"] == "set_animation"]
    assert len(anim) == 1
    clips = {a["path"]: a["clip"] for a in anim[0]["animations"]}
    segments = [p for p in clips if "/club/shaft/" in p]
    assert len(segments) == len(g.stations) - 1  # one cylinder per drawing segment of the bent shaft
    head = clips["/meshcat/club/head"]
    track = next(t for t in head["tracks"] if t["name"] == ".position")
    assert [k["time"] for k in track["keys"]] == list(range(len(pose)))  # a keyframe per drawn instant
    positions = np.array([k["value"] for k in track["keys"]])
    assert np.allclose(positions, pose.head_origin, atol=1e-9)
    grip = next(t for t in clips["/meshcat/club/grip_frame"]["tracks"] if t["name"] == ".position")
    assert np.allclose([k["value"] for k in grip["keys"]], pose.butt, atol=1e-9)  # the grip frame C at the butt
    objects = {c["path"] for c in cmds if c["type"] == "set_object"}
    assert {"/meshcat/club/head/body", "/meshcat/club/head/face", "/meshcat/scene/ball", "/meshcat/scene/trail"} <= objects


def test_viewer_owns_its_server_and_leaves_no_process(swing):
    pytest.importorskip("meshcat")
    from golf_env.viz.meshcat import Viewer

    _, _, g = swing
    viewer = Viewer(g)
    proc = viewer.server.proc
    assert proc.poll() is None
    viewer.close()
    viewer.close()
    assert proc.poll() is not None
    assert not Path(f"/proc/{proc.pid}").exists() or "golf_env.viz.meshcat_server" not in \
        Path(f"/proc/{proc.pid}/cmdline").read_bytes().decode(errors="replace")


# ---- the standalone page in a real browser -------------------------------------------------------------
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMEDRIVER = shutil.which("chromedriver")


@pytest.fixture(scope="module")
def browser():
    pytest.importorskip("meshcat")
    webdriver = pytest.importorskip("selenium.webdriver")
    if not (CHROMIUM and CHROMEDRIVER):
        pytest.skip("needs Chromium and ChromeDriver (.ci/run installs Debian's chromium and chromium-driver)")
    from selenium.webdriver.chrome.service import Service

    os.environ.setdefault("SE_OFFLINE", "true")  # never let Selenium Manager look for downloads
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
              "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update",
              "--disable-sync", "--window-size=640,480"):
        opts.add_argument(a)
    driver = webdriver.Chrome(options=opts, service=Service(CHROMEDRIVER))
    yield driver
    driver.quit()


def _shot(driver):
    import imageio.v3 as iio

    return iio.imread(driver.get_screenshot_as_png())[..., :3].astype(int)


def test_standalone_html_draws_the_club_and_animates(swing, browser, meshcat_server, tmp_path):
    import time

    from selenium.webdriver.support.ui import WebDriverWait

    from golf_env.viz.html import swing_html

    result, report, _ = swing
    t_imp = report["time_s"]
    page = swing_html(result, fps=30.0, slowdown=10.0, impact_time=t_imp, caption="test swing", server=meshcat_server)
    assert "<script src=" not in page and "http://" not in page.split("<script>")[0]  # self-contained
    path = tmp_path / "swing.html"
    path.write_text(page)
    browser.get(path.as_uri() + "#t=0.15")
    WebDriverWait(browser, 60).until(lambda d: d.execute_script("return window.golfReady === true"))
    time.sleep(0.5)
    early = _shot(browser)
    browser.execute_script("viewer.set_property(['meshcat', 'club'], 'visible', false); viewer.set_dirty()")
    time.sleep(0.5)
    no_club = _shot(browser)
    browser.execute_script("viewer.set_property(['meshcat', 'club'], 'visible', true); golfSeek(arguments[0]); viewer.set_dirty()", t_imp)
    time.sleep(0.5)
    late = _shot(browser)
    h, w, _ = early.shape
    club_early = np.abs(early - no_club).sum(-1) > 30
    club_late = np.abs(late - no_club).sum(-1) > 30
    assert club_early.sum() > 50 and club_late.sum() > 50  # the club is drawn at both times
    for m in (club_early, club_late):
        y, x = np.argwhere(m).mean(0)
        assert 0.1 * w < x < 0.9 * w and 0.02 * h < y < 0.98 * h  # inside the view, not a stray overlay
    # at impact the head is by the ball, low in the down-the-line view; early in the downswing it is high
    assert np.argwhere(club_late)[:, 0].max() > np.argwhere(club_early)[:, 0].max() + 20
    assert (np.abs(early - late).sum(-1) > 30).sum() > 50  # two animation times render differently


# ---- result folders, plots and the commands ------------------------------------------------------------
@pytest.fixture(scope="module")
def result_dir(tmp_path_factory):
    from golf_env.cli import main

    out = tmp_path_factory.mktemp("sim") / "default"
    assert main(["simulate", "--out", str(out)]) == 0
    return out


def test_a_saved_swing_loads_back_as_the_same_result(result_dir, swing):
    from golf_env.simulate import load_result

    result, _, _ = swing
    back = load_result(result_dir)
    assert np.array_equal(back.q, result.q) and np.array_equal(back.kin.R, result.kin.R)
    assert np.abs(back.cg[0] - result.cg[0]).max() == 0.0  # the model rebuilt from club.yaml is the same model
    assert np.array_equal(back.head_rotation, result.head_rotation)
    assert np.array_equal(back.grip_wrench[0], result.grip_wrench[0])


def test_a_broken_result_folder_names_its_file_and_field(result_dir, tmp_path):
    from golf_env.errors import ConfigError
    from golf_env.simulate import load_result

    bad = tmp_path / "bad"
    shutil.copytree(result_dir, bad)
    (bad / "club.yaml").unlink()
    with pytest.raises(ConfigError, match=r"club\.yaml.*not found"):
        load_result(bad)
    shutil.copy(result_dir / "club.yaml", bad / "club.yaml")
    data = dict(np.load(bad / "swing.npz"))
    del data["kin_omega"]
    np.savez(bad / "swing.npz", **data)
    with pytest.raises(ConfigError, match=r"swing\.npz: field 'kin_omega'"):
        load_result(bad)
    # a swing written before the exact head existed was the first-order head's, and reloads as that model;
    # one written with the removed second-order head is refused, naming the field
    import json

    data = dict(np.load(result_dir / "swing.npz"))
    options = json.loads(str(data["options"]))
    assert options.pop("exact_head") is True
    data["options"] = np.array(json.dumps(options))
    np.savez(bad / "swing.npz", **data)
    assert load_result(bad).model.options.exact_head is False
    data["options"] = np.array(json.dumps({**options, "second_order_inertia": True}))
    np.savez(bad / "swing.npz", **data)
    with pytest.raises(ConfigError, match=r"swing\.npz: field 'options'.*second_order_inertia"):
        load_result(bad)
    # Python objects (a pickle inside the archive) are refused, naming the field, and never loaded
    data["options"] = np.array(json.dumps(options))
    data["q"] = np.array([{"a": 1}, None], dtype=object)
    np.savez(bad / "swing.npz", **data)
    with pytest.raises(ConfigError, match=r"swing\.npz: field 'q': holds Python objects in 'q'"):
        load_result(bad)
    (bad / "swing.npz").write_bytes(b"not an archive")
    with pytest.raises(ConfigError, match="not a readable"):
        load_result(bad)


def test_plot_command_writes_every_figure_as_png_and_svg(result_dir, tmp_path, capsys):
    import imageio.v3 as iio

    from golf_env.cli import main
    from golf_env.viz.plots import FIGURES

    out = tmp_path / "plots"
    assert main(["plot", str(result_dir), "--out", str(out)]) == 0
    assert "wrote 10 files" in capsys.readouterr().out
    for name in FIGURES:
        png = iio.imread(out / f"{name}.png")
        assert png.ndim == 3 and png.shape[0] > 300 and png.shape[1] > 500
        assert (out / f"{name}.svg").read_text().lstrip().startswith("<?xml")
    assert main(["plot", str(result_dir), "--out", str(out)]) == 2  # an existing result needs --overwrite
    assert main(["plot", str(result_dir), "--out", str(out), "--formats", "bmp"]) == 2
    assert "--formats" in capsys.readouterr().err


def test_view_command_writes_a_page_and_a_video(result_dir, tmp_path, capsys):
    pytest.importorskip("meshcat")
    pytest.importorskip("imageio_ffmpeg")
    import imageio.v3 as iio

    from golf_env.cli import main

    page, video = tmp_path / "v" / "swing.html", tmp_path / "v" / "swing.gif"
    assert main(["view", str(result_dir), "--html", str(page), "--video", str(video), "--fps", "20",
                 "--slowdown", "2", "--size", "160x120", "--exaggerate", "3"]) == 0
    out = capsys.readouterr().out
    html = page.read_text()
    assert "deformation x3" in html and html.count("viewer.handle_command_bytearray") > 20
    frames = iio.imread(video)
    t = np.load(result_dir / "swing.npz")["t"]
    expected = len(frame_times(t, 20.0, 2.0))
    assert frames.shape[0] == expected and frames.shape[1:3] == (120, 160)
    assert f"({expected} frames" in out
    mp4 = tmp_path / "v" / "swing.mp4"
    assert main(["view", str(result_dir), "--video", str(mp4), "--size", "160x120", "--window", "0.2,0.3"]) == 0
    assert mp4.stat().st_size > 1000
    # refused before any work: an existing file, nothing to do, a bad window
    for argv, field in ((["--html", str(page)], "--html"), ([], "--html"), (["--video", "x.mp4", "--window", "0.3,0.2"],
                                                                            "T0,T1")):
        assert main(["view", str(result_dir), *argv]) == 2
        assert field in capsys.readouterr().err
    assert not list(page.parent.glob(".*partial*"))  # no temporary file left behind


def test_view_fails_cleanly_on_a_missing_result_or_a_missing_extra(result_dir, tmp_path, capsys, monkeypatch):
    """A result folder that is not there is named, and nothing is left where the page would go; a
    base install without the viz extra gets one line naming the extra, not an internal error."""
    import sys

    from golf_env.cli import main

    page = tmp_path / "out" / "swing.html"
    assert main(["view", str(tmp_path / "nothere"), "--html", str(page)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "nothere: not found" in err[0]
    assert not (tmp_path / "out").exists()  # no folder, no temporary file
    assert main(["plot", str(tmp_path / "nothere")]) == 2
    assert "nothere: not found" in capsys.readouterr().err and not (tmp_path / "nothere").exists()
    monkeypatch.setitem(sys.modules, "imageio", None)  # as if the viz extra were not installed
    monkeypatch.setitem(sys.modules, "imageio.v3", None)
    assert main(["view", str(result_dir), "--video", str(tmp_path / "s.mp4")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "golf_env[viz]" in err[0] and "internal error" not in err[0]
    assert not list(tmp_path.glob(".s.partial*"))


def _children(pid: int) -> list:
    """The pids whose parent is ``pid`` (Linux /proc)."""
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                ppid = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            if ppid == pid:
                out.append(int(d.name))
    return out


def _gone(pid: int, within: float = 15.0) -> bool:
    import time

    end = time.monotonic() + within
    while time.monotonic() < end:
        try:
            state = (Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            return True
        if state == "Z":  # exited, not yet reaped by its (dead) parent's reaper
            return True
        time.sleep(0.1)
    return False


@pytest.mark.parametrize("signame", ["SIGTERM", "SIGHUP", "SIGINT", "SIGKILL"])
def test_the_served_viewer_s_meshcat_server_ends_with_its_parent(result_dir, tmp_path, signame):
    """`golf-env view --serve` killed by SIGTERM, SIGHUP, Ctrl-C or even SIGKILL: its meshcat server
    does not outlive it (a with-block and finaliser on the first three, the kernel's parent-death
    signal on the last)."""
    import signal
    import subprocess
    import sys

    pytest.importorskip("meshcat")
    if not Path("/proc/self/stat").exists():
        pytest.skip("needs Linux's /proc")
    # as from a terminal: Ctrl-C's signal not ignored (a background job, as CI may run the suite, inherits
    # SIGINT ignored, and Python then never raises KeyboardInterrupt)
    proc = subprocess.Popen([sys.executable, "-m", "golf_env.cli", "view", str(result_dir), "--serve"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        line = proc.stdout.readline()
        assert "meshcat viewer at http://127.0.0.1" in line, proc.stderr.read() if proc.poll() is not None else line
        servers = [c for c in _children(proc.pid)
                   if "meshcat_server" in (Path("/proc") / str(c) / "cmdline").read_text()]
        assert len(servers) == 1
        proc.send_signal(getattr(signal, signame))
        proc.wait(timeout=30)
        assert _gone(servers[0]), f"the meshcat server {servers[0]} outlived its parent after {signame}"
    finally:
        if proc.poll() is None:
            proc.kill()


def test_record_video_writes_the_episode_in_stated_slow_motion(tmp_path):
    # Gymnasium's RecordVideo (moviepy, in the viz extra) on RobotSwing's rgb_array frames: one frame per
    # 2 ms control step played at render_fps = 50, i.e. 10x slower than real time (SLOW_MOTION)
    pytest.importorskip("moviepy")
    import gymnasium as gym
    import imageio.v3 as iio

    import golf_env  # noqa: F401
    from golf_env.envs.robot_swing import SLOW_MOTION

    env = gym.make("golf_env/RobotSwing-v4", render_mode="rgb_array", width=160, height=120)
    assert env.metadata["render_fps"] == 50 and env.unwrapped.dt * env.metadata["render_fps"] * SLOW_MOTION == 1.0
    env = gym.wrappers.RecordVideo(env, str(tmp_path / "video"), episode_trigger=lambda e: e == 0,
                                   disable_logger=True)
    env.reset(seed=0)
    steps = 0
    for _ in range(60):
        steps += 1
        if any(env.step(np.array([0.6, 0.0, 0.0], np.float32))[2:4]):
            break
    env.close()
    (video,) = sorted((tmp_path / "video").glob("*.mp4"))
    frames = iio.imread(video)
    assert frames.shape[0] == steps + 1 and frames.shape[1:] == (120, 160, 3)
    meta = iio.immeta(video)
    assert meta["fps"] == pytest.approx(50.0)
    assert meta["duration"] == pytest.approx((steps + 1) / 50.0, abs=0.05)  # 60 steps = 0.12 s of swing in 1.2 s
