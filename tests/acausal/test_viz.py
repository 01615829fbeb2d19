"""Tests of acausal.viz: scene building, validation, recording, and -- in
headless Chromium (Debian's /usr/bin/chromium, see .ci/install_browser.sh) --
that the live server and the standalone html really draw the scene."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

viser = pytest.importorskip("viser")

from acausal import viz  # noqa: E402
from acausal.viz import Visual, VizError  # noqa: E402

_HERE = Path(__file__).resolve()
_spec = importlib.util.spec_from_file_location("conftest_browser", _HERE.parents[1] / "conftest_browser.py")
browser = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(browser)

needs_chromium = pytest.mark.skipif(
    not browser.have_chromium(), reason="/usr/bin/chromium is absent (run .ci/install_browser.sh)"
)

RED = (0.85, 0.08, 0.08)


class Res:
    """A minimal simulation result: res.t and res[name]."""

    def __init__(self, t, data):
        self.t = np.asarray(t, dtype=float)
        self._d = {k: np.asarray(v, dtype=float) for k, v in data.items()}

    def __getitem__(self, name):
        return self._d[name]


def moving_box_result(n=201, duration=2.0):
    """A box moving 1 m along +x over `duration` seconds, rotating about z."""
    t = np.linspace(0.0, duration, n)
    ang = 0.25 * np.pi * t / duration
    return Res(
        t,
        {
            "body.r[0]": t / duration,
            "body.r[1]": 0.0 * t,
            "body.r[2]": 0.0 * t + 0.15,
            "body.q[0]": np.cos(ang / 2),
            "body.q[1]": 0.0 * t,
            "body.q[2]": 0.0 * t,
            "body.q[3]": np.sin(ang / 2),
            "spring.p": 2e5 + 1e5 * np.sin(np.pi * t),
            "spring.h": 0.2 + 0.05 * np.sin(np.pi * t),
        },
    )


def box_visuals():
    return [Visual("box", "body", size=(0.3, 0.3, 0.3), color=RED, name="carbody")]


# ---------------------------------------------------------------------------
# No browser
# ---------------------------------------------------------------------------


def test_import_does_not_import_viser():
    code = "import sys, acausal.viz; assert 'viser' not in sys.modules, 'viser imported eagerly'"
    root = _HERE.parents[2]
    r = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr


def test_missing_viser_message(monkeypatch):
    monkeypatch.setitem(sys.modules, "viser", None)  # makes `import viser` raise ImportError
    with pytest.raises(ImportError, match=r"pip install acausal\[viz\]"):
        viz.record(moving_box_result(), box_visuals())


@pytest.fixture
def server():
    s = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield s
    s.stop()


def test_update_sets_pose_colour_height(server):
    res = moving_box_result()
    visuals = [
        Visual("box", "body", size=(0.3, 0.3, 0.3), offset=(0.1, 0.0, 0.0), name="b"),
        Visual(
            "cylinder",
            "spring",
            size=(0.1, 0.2),
            offset=(0.0, 0.0, 0.5),
            color_signal="spring.p",
            color_range=(1e5, 3e5),
            scale_signal="spring.h",
        ),
        Visual("sphere", "", size=(0.05,), offset=(1.0, 2.0, 3.0)),
        Visual("mesh", "body", mesh=(np.eye(3), np.array([[0, 1, 2]]))),
    ]
    scene = viz.build_scene(server, visuals)
    k = 100  # t = 1 s: x = 0.5, rotation 45/2 deg about z
    scene.update(res, k)
    b, cyl, sph, mesh = scene.handles
    ang = 0.25 * np.pi * 0.5
    # Offset (0.1, 0, 0) is in body axes: rotated by the body's quaternion.
    np.testing.assert_allclose(b.position, [0.5 + 0.1 * np.cos(ang), 0.1 * np.sin(ang), 0.15], atol=1e-9)
    np.testing.assert_allclose(b.wxyz, [np.cos(ang / 2), 0, 0, np.sin(ang / 2)], atol=1e-9)
    np.testing.assert_allclose(mesh.position, [0.5, 0.0, 0.15], atol=1e-9)
    # "spring" has no r / q: only the offset places it.
    np.testing.assert_allclose(cyl.position, [0.0, 0.0, 0.5])
    np.testing.assert_allclose(cyl.height, res["spring.h"][k])
    # p = 2e5 at t = 1 s: middle of the colour range.
    assert tuple(cyl.color) == tuple(int(round(c * 255)) for c in viz.colormap(0.5))
    np.testing.assert_allclose(sph.position, [1.0, 2.0, 3.0])
    scene.update(res, 50)  # p = 3e5: top of the range, the yellow end of the map
    assert tuple(cyl.color) == tuple(int(round(c * 255)) for c in viz.colormap(1.0)) == (253, 231, 37)
    scene.update(res, 0)
    np.testing.assert_allclose(b.position, [0.1, 0.0, 0.15], atol=1e-9)
    np.testing.assert_allclose(cyl.height, 0.2)
    scene.update(res, -1)
    np.testing.assert_allclose(mesh.position, [1.0, 0.0, 0.15], atol=1e-9)
    with pytest.raises(IndexError):
        scene.update(res, 201)


def test_base_anchored_cylinder_grows_from_its_seat(server):
    # an air spring standing on a rotating body: the bottom face stays at the frame's point, the centre
    # is half the current height along the frame's z axis
    res = moving_box_result()
    tilt = 0.3
    res._d["body.q[0]"] = np.full(res.t.size, np.cos(tilt / 2))      # rotated about x by 0.3 rad
    res._d["body.q[1]"] = np.full(res.t.size, np.sin(tilt / 2))
    res._d["body.q[3]"] = np.zeros(res.t.size)
    vis = Visual("cylinder", "body", size=(0.1, 0.2), offset=(0.0, 0.5, 0.0), anchor="base",
                 scale_signal="spring.h", opacity=0.5)
    scene = viz.build_scene(server, [vis])
    for k in (0, 50, 150):
        scene.update(res, k)
        h = res["spring.h"][k]
        seat = np.array([res["body.r[0]"][k], 0.0, 0.15]) + np.array([0.0, 0.5 * np.cos(tilt), 0.5 * np.sin(tilt)])
        axis = np.array([0.0, -np.sin(tilt), np.cos(tilt)])
        np.testing.assert_allclose(scene.handles[0].position, seat + 0.5 * h * axis, atol=1e-12)
        np.testing.assert_allclose(scene.handles[0].height, h)
    with pytest.raises(VizError, match="anchor='base' is only supported for cylinders"):
        viz.build_scene(server, [Visual("box", "body", size=(1, 1, 1), anchor="base")])
    with pytest.raises(VizError, match="opacity must be in 0..1"):
        viz.build_scene(server, [Visual("box", "body", size=(1, 1, 1), opacity=2.0)])


def test_scene_from_a_compiled_model(server):
    # the visuals every part declares: a body's shape and a prescribed frame's shape with an offset
    from acausal import Component, time
    from components.mechanics3d import PrescribedMotion, RigidBody

    m = Component(name="two_shapes")
    m.add("body", RigidBody(g=[0.0, 0.0, -9.81], shape=("sphere", (0.1,), RED)))
    m.add("shaker", PrescribedMotion(position=(0.5 * time, 0.0, 0.0), shape=("box", (1, 1, 1), RED, (0, 0, -0.5))))
    cm = m.compile()
    res = cm.simulate(1.0, interval=0.5)
    scene = viz.build_scene(server, cm)
    assert [v.frame for v in scene.visuals] == ["body", "shaker.frame"]
    scene.update(res, -1)
    np.testing.assert_allclose(scene.handles[0].position, [0.0, 0.0, -9.81 / 2], atol=1e-6)   # free fall
    np.testing.assert_allclose(scene.handles[1].position, [0.5, 0.0, -0.5], atol=1e-12)


def test_cylinder_between_two_frames_follows_them(server):
    # a point spring from a fixed anchor to the moving box: centre at the midpoint, length the distance,
    # local z along the line
    res = moving_box_result()
    n = res.t.size
    res._d.update({"anchor.r[0]": np.full(n, 0.5), "anchor.r[1]": np.full(n, 1.0), "anchor.r[2]": np.full(n, 0.15),
                   "above.r[0]": np.zeros(n), "above.r[1]": np.zeros(n), "above.r[2]": np.full(n, 1.15)})
    scene = viz.build_scene(server, [Visual("cylinder", "anchor", size=(0.02,), to_frame="body"),
                                     Visual("cylinder", "above", size=(0.02,), to_frame="body")])
    for k in (0, 100, 200):       # at k = 0 the second one points straight down (the -z special case)
        scene.update(res, k)
        b = np.array([res["body.r[0]"][k], 0.0, 0.15])
        for h, a in zip(scene.handles, (np.array([0.5, 1.0, 0.15]), np.array([0.0, 0.0, 1.15]))):
            np.testing.assert_allclose(h.position, (a + b) / 2, atol=1e-12)
            np.testing.assert_allclose(h.height, np.linalg.norm(b - a), rtol=1e-12)
            w, x, y, z = h.wxyz          # third column of the rotation matrix: where local z points
            axis = [2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)]
            np.testing.assert_allclose(axis, (b - a) / np.linalg.norm(b - a), atol=1e-12)
    with pytest.raises(VizError, match="to_frame 'nobody'"):
        viz.record(res, [Visual("cylinder", "anchor", size=(0.02,), to_frame="nobody")])
    with pytest.raises(VizError, match="drop scale_signal"):
        viz.build_scene(server, [Visual("cylinder", "anchor", size=(0.02,), to_frame="body", scale_signal="spring.h")])


def test_camera_is_checked():
    with pytest.raises(VizError, match="camera must be"):
        viz.record(moving_box_result(), box_visuals(), camera=((0, 0, 1), (0, 0)))


@pytest.mark.parametrize(
    "visual, message",
    [
        (Visual("box", "bodyy", size=(1, 1, 1), name="chassis"), r"chassis.*bodyy\.r\[0\.\.2\].*offset"),
        (
            Visual("box", "body", size=(1, 1, 1), color_signal="nope.p", name="bag"),
            r"bag.*color_signal 'nope\.p'",
        ),
        (Visual("cylinder", "body", size=(0.1, 0.2), scale_signal="spring.x"), r"scale_signal 'spring\.x'"),
        (Visual("box", "body", size=(1, 1)), r"box needs size=\(lx, ly, lz\)"),
        (Visual("cone", "body", size=(1,)), r"kind must be one of"),
        (Visual("mesh", "body"), r"mesh needs mesh="),
        (Visual("sphere", "body", size=(1,), scale_signal="spring.h"), r"only supported for cylinders"),
    ],
)
def test_bad_visuals_are_named(visual, message, tmp_path):
    with pytest.raises(VizError, match=message):
        viz.record(moving_box_result(), [visual], viser_path=tmp_path / "x.viser")
    assert not (tmp_path / "x.viser").exists()


def test_partial_position_is_an_error():
    res = moving_box_result()
    del res._d["body.r[2]"]
    with pytest.raises(VizError, match=r"lacks body\.r\[2\]"):
        viz.record(res, box_visuals())


def test_serve_rejects_unknown_signal():
    with pytest.raises(VizError, match=r"signal 'body\.v'"):
        viz.serve(moving_box_result(), box_visuals(), signals=["body.v"], block=False)


def test_record_writes_viser_and_standalone_html(tmp_path):
    res = moving_box_result()
    out_v, out_h = tmp_path / "sub" / "run.viser", tmp_path / "sub" / "run.html"
    data = viz.record(res, box_visuals(), viser_path=out_v, html_path=out_h, fps=20)
    assert out_v.read_bytes() == data and len(data) > 100
    html = out_h.read_text(encoding="utf-8")
    assert "window.__VISER_EMBED_DATA__=" in html
    # Self-contained: no script or stylesheet is loaded from elsewhere.
    assert 'src="http' not in html and "<script src=" not in html and 'rel="stylesheet" href' not in html
    # Atomic writes leave no temporary files behind.
    assert sorted(p.name for p in out_v.parent.iterdir()) == ["run.html", "run.viser"]


# ---------------------------------------------------------------------------
# In the browser
# ---------------------------------------------------------------------------


def red_mask(img: np.ndarray) -> np.ndarray:
    """Pixels of the (shaded) red box."""
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return (r > 90) & (r - np.maximum(g, b) > 50) & (r > 1.6 * np.maximum(g, b))


def red_centroid(img: np.ndarray):
    m = red_mask(img)
    if m.sum() < 200:
        return None
    ys, xs = np.nonzero(m)
    return float(xs.mean()), float(ys.mean()), int(m.sum())


def canvas_region(chrome) -> tuple[int, int, int, int]:
    x, y, w, h = chrome.rect("canvas")
    return int(x), int(y), int(x + w), int(y + h)


def crop(img, region):
    x0, y0, x1, y1 = region
    return img[y0:y1, x0:x1]


def wait_for_box(chrome, region, timeout=30.0, pred=lambda c: True):
    end = time.monotonic() + timeout
    while True:
        img = crop(chrome.screenshot(), region)
        c = red_centroid(img)
        if c is not None and pred(c):
            return img, c
        if time.monotonic() > end:
            raise AssertionError(f"the red box did not appear as expected (last centroid {c})")
        time.sleep(0.3)


@needs_chromium
def test_serve_renders_in_chromium(tmp_path):
    res = moving_box_result()
    t0 = time.monotonic()
    server = viz.serve(res, box_visuals(), signals=["spring.p"], block=False)
    try:
        port = server.get_port()
        with browser.Chromium(width=1280, height=720) as chrome:
            chrome.navigate(f"http://127.0.0.1:{port}/")
            x0, y0, x1, y1 = canvas_region(chrome)
            chrome.rect(".mantine-Slider-root")  # wait for the GUI
            # Leave out the control panel floating over the canvas (its plot has a red marker).
            panel_x = chrome.eval(
                "(() => { let e = document.querySelector('.mantine-Slider-root');"
                " while (e && getComputedStyle(e).position !== 'absolute') e = e.parentElement;"
                " return e ? e.getBoundingClientRect().x : null; })()"
            )
            assert panel_x and panel_x > 0.5 * x1
            region = (x0, y0, min(x1, int(panel_x)), y1)
            chrome.hide_notifications()
            img, (cx0, cy0, n0) = wait_for_box(chrome, region)
            # A real 3-D render: shading, grid, shadows -> many colours.
            colours = np.unique((img // 8).reshape(-1, 3), axis=0)
            assert len(colours) > 60, f"only {len(colours)} distinct colours: blank canvas?"
            assert n0 > 500
            # Drag the GUI time slider to its end: the server moves the box 1 m along +x.
            sx, sy, sw, sh = chrome.rect(".mantine-Slider-root")
            chrome.click(sx + sw - 1, sy + sh / 2)
            img2, (cx1, cy1, n1) = wait_for_box(chrome, region, pred=lambda c: c[0] > cx0 + 80)
            player = server._acausal_player
            assert player.k == len(res.t) - 1
            # Play (from the end it starts over): the server animates the box back from x = 0.
            chrome.click_text("button", "Play")
            end = time.monotonic() + 10
            while not (player.playing and 0 < player.k < len(res.t) - 1) and time.monotonic() < end:
                time.sleep(0.05)
            assert player.playing and 0 < player.k < len(res.t) - 1
            wait_for_box(chrome, region, pred=lambda c: c[0] < cx1 - 40)
            chrome.screenshot(str(tmp_path / "serve.png"))
    finally:
        server.stop()
    assert time.monotonic() - t0 < 60


@needs_chromium
def test_recorded_html_plays_from_file(tmp_path):
    res = moving_box_result()
    html = tmp_path / "moving box.html"  # a space, to check file:// URL quoting
    viz.record(res, box_visuals(), html_path=html, fps=30)
    t0 = time.monotonic()
    with browser.Chromium() as chrome:
        chrome.navigate(html.as_uri())
        # The playback bar appears once the embedded recording is decoded.
        chrome.rect(".mantine-Slider-root")
        region = canvas_region(chrome)
        chrome.hide_notifications()

        def seek(fraction, want):
            # Clicking the playback slider seeks there and pauses playback.  The
            # first click can land while the bar is still laying out: retry.
            for _ in range(5):
                sx, sy, sw, sh = chrome.rect(".mantine-Slider-root")
                chrome.click(sx + fraction * sw, sy + sh / 2)
                time.sleep(0.4)
                shown = float(chrome.eval("document.querySelector('input').value"))
                if abs(shown - want) < 0.1:
                    break
            return shown

        t_a = seek(0.1, 0.2)
        time.sleep(1.0)
        img_a, (xa, ya, na) = wait_for_box(chrome, region)
        t_b = seek(0.9, 1.8)
        time.sleep(1.0)
        img_b, (xb, yb, nb) = wait_for_box(chrome, region)
        chrome.screenshot(str(tmp_path / "late.png"))
    assert t_a == pytest.approx(0.2, abs=0.1) and t_b == pytest.approx(1.8, abs=0.1)
    # The box moved ~0.8 m along +x, which the default camera shows to the right.
    assert xb - xa > 100, (xa, xb)
    diff = np.abs(img_a.astype(int) - img_b.astype(int)).sum(axis=2) > 30
    assert diff.sum() > 1000
    # Going back shows the early picture again (the player rewinds the scene).
    assert time.monotonic() - t0 < 60
