"""Viewer speed: headless rgb_array frames per second (VTK off-screen on the CPU) at three sizes and
both cameras, a RobotSwing-v4 step with and without rendering, the meshcat viewer's live update and
animation upload, and the standalone HTML export.

    python benchmarks/bench_render.py [--frames 200]
"""

import argparse
import time

import gymnasium as gym
import numpy as np

import golf_env  # noqa: F401
from golf_env.simulate import simulate
from golf_env.viz.scene import club_geometry, swing_pose


def rate(fn, n: int) -> float:
    fn(0)
    t0 = time.perf_counter()
    for i in range(n):
        fn(i)
    return n / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=200)
    n = ap.parse_args().frames
    from golf_env.viz.render import Renderer

    result = simulate("driver-S", "default", full_history=True)
    g = club_geometry(result.model)
    pose = swing_pose(result, g)
    print(f"swing: {len(pose)} nodes; rgb_array frames (VTK off-screen, CPU):")
    for camera in ("down-the-line", "face-on"):
        for w, h in ((320, 240), (480, 360), (640, 480)):
            with Renderer(g, w, h, camera=camera) as r:
                fps = rate(lambda i: r.render(pose, i % len(pose)), n)
            print(f"  {camera:14s} {w}x{h}: {fps:7.0f} frames/s ({1e3 / fps:.2f} ms)")
    t0 = time.perf_counter()
    p = swing_pose(result, g, fps=30, slowdown=10)
    print(f"pose of the whole swing at 30 fps, 10x slow: {len(p)} frames in {1e3 * (time.perf_counter() - t0):.1f} ms")

    for mode in (None, "rgb_array"):
        env = gym.make("golf_env/RobotSwing-v4", render_mode=mode).unwrapped
        env.reset(seed=0)
        a = np.array([0.2, 0.3, 0.0], dtype=np.float32)

        def step(i, env=env, mode=mode):
            if env.step(a)[2]:
                env.reset()
            if mode:
                env.render()

        print(f"RobotSwing-v4 step{' + render()' if mode else '':12s}: {rate(step, n):7.0f} steps/s")
        env.close()

    try:
        import meshcat  # noqa: F401
    except ImportError:
        print("meshcat not installed: viewer timings skipped")
        return
    from golf_env.viz.html import swing_html
    from golf_env.viz.meshcat import MeshcatServer, Viewer

    t0 = time.perf_counter()
    with MeshcatServer() as server:
        t_server = time.perf_counter() - t0
        with Viewer(g, server=server, trail=False) as v:
            print(f"meshcat: server start {t_server:.2f} s; live show() {rate(lambda i: v.show(pose, i % len(pose)), n):.0f}"
                  f" updates/s (18 transforms each)")
            t0 = time.perf_counter()
            v.animate(p, fps=30)
            print(f"meshcat: animation of {len(p)} frames uploaded in {time.perf_counter() - t0:.2f} s")
        t0 = time.perf_counter()
        page = swing_html(result, fps=30, slowdown=10, server=server)
        print(f"standalone HTML: {len(page) / 1e6:.2f} MB in {time.perf_counter() - t0:.2f} s")


if __name__ == "__main__":
    main()
