"""The interactive viewer (`choreo view`) on a virtual X server: Xvfb, with Mesa's llvmpipe for
OpenGL 3.3. Keys and mouse input are synthesised with xdotool while the window runs, and the
viewer's log (CHOREO_VIEWER_LOG, one line per drawn frame) tells what happened: Space pauses the
playback, Right steps once, Left and Home scrub back and restore earlier states exactly (the centre
of mass printed with 17 digits matches the one logged when that frame was first shown), S writes a
screenshot that shows the scene, Escape closes the window; drags orbit and pan, the wheel zooms and
a click picks, but not over a panel; a press that an object takes (a test controller's disc) makes
the drag that object's: it hears the press, every move and the release with the rays through the
pointer, and the camera stays put, while a drag that starts elsewhere orbits; dragging a control
point of the path editor (scenes/path_edit.py) moves it with the pointer and re-warps the walk; a faulting world pauses on its last good frame; --frames
closes the window by itself; a LIVE record list (the antagonistic actuator's animation) is drawn as
a tree of records, and edits made through the widgets' code (CHOREO_VIEWER_EDITS) add, change and
remove records, with the kernel's refusal shown under the list. Skipped where Xvfb or xdotool is
missing, or where the viewer plugin was not built."""

import ast
import os
import select
import shutil
import subprocess
import sys
import time
import unittest
import warnings

import numpy as np

from helpers import BUILD_DIR, CHOREO, SOURCE_DIR, TempDirMixin

sys.path.insert(0, os.path.join(SOURCE_DIR, "tests", "golden"))
from run_image import read_png  # noqa: E402  (the repository's pure-Python PNG reader)

SHOWCASE = os.path.join(SOURCE_DIR, "scenes", "showcase.py")
PATH_EDIT = os.path.join(SOURCE_DIR, "scenes", "path_edit.py")
HAVE_TOOLS = bool(shutil.which("Xvfb") and shutil.which("xdotool"))
VIEWER_BUILT = not BUILD_DIR or os.path.exists(os.path.join(BUILD_DIR, "plugins", "render_gl.so"))
WAIT = 45.0  # s for one expected change in the log; software OpenGL on a busy machine is slow

# stiff springs and a large step: the world blows up within a few steps
EXPLODING = """import choreo
world = choreo.World(dt=0.01)
world.add("choreo.particles.spring_chain", name="chain", masses=5, stiffness=1e12)
world.run(until=1.0)
"""

# a two-DOF arm whose actuator plays two poses: the animation is a LIVE record list
ANIMATED = """import choreo
world = choreo.World(dt=5e-4, ground=False)
arm = world.add("choreo.articulated.character", name="arm", model="rig_arm2",
                ground_contact=False)
world.add("choreo.antagonistic.actuator", name="drive", target=arm,
          low_set_point=[-3.5, -3.5], high_set_point=[3.5, 3.5],
          animation=[{"time": 0.0, "duration": 0.5, "pose": [0.3, -0.2], "tension": [20.0]},
                     {"time": 1.0, "duration": 0.8, "pose": [-0.4, 0.5],
                      "transition": "linear"}])
world.run(until=2.0)
"""


def parse_log(path):
    """The log's complete lines as dicts of strings ("frame", "playing", "current", "com", ...)."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        text = f.read()
    lines = text.split("\n")[:-1]  # the last piece may be a line still being written
    return [dict(field.split("=", 1) for field in line.split()) for line in lines if line]


def vector(text):
    return np.array([float(v) for v in text.split(",")])


def camera(line):
    """(eye, target, picks offered so far) of one log line."""
    return vector(line["eye"]), vector(line["target"]), int(line["picks"])


def pinhole(line):
    """(eye, forward, right, up, tan of half the vertical field of view) of one log line's camera,
    the pinhole model the viewer draws with and casts pick rays through."""
    eye, target, up = vector(line["eye"]), vector(line["target"]), vector(line["up"])
    forward = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    return eye, forward, right, np.cross(right, forward), np.tan(0.5 * float(line["fov"]))


def ground_under_pixel(line, x, y, width, height):
    """Where the ray through window pixel (x, y) meets the ground plane z = 0 (x, y)."""
    eye, forward, right, up, half_h = pinhole(line)
    half_w = half_h * width / height
    d = forward + (2.0 * x / width - 1.0) * half_w * right + (1.0 - 2.0 * y / height) * half_h * up
    t = -eye[2] / d[2]
    return (eye + t * d)[:2]


def pixel_of(line, point, width, height):
    """The window pixel (x, y) where a world point is drawn."""
    eye, forward, right, up, half_h = pinhole(line)
    half_w = half_h * width / height
    d = np.asarray(point, dtype=np.float64) - eye
    depth = d @ forward
    return (0.5 * (d @ right / depth / half_w + 1.0) * width,
            0.5 * (1.0 - d @ up / depth / half_h) * height)


# a controller that takes drags on a disc at (0.8, 0.3), radius 0.4 m, and records what it hears
DRAG_PAD = """import choreo
world = choreo.World(dt=0.01)
world.add("choreo_test.drag.pad", name="pad", center=(0.8, 0.3), radius=0.4)
world.run(until=100.0)
"""


class VirtualDisplay:
    """An Xvfb server on a display number it picks itself (-displayfd), so parallel runs never
    collide."""

    def __init__(self):
        read_end, write_end = os.pipe()
        self.process = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write_end), "-screen", "0", "1280x1024x24",
             "-nolisten", "tcp"],
            pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        os.close(write_end)
        number = b""
        deadline = time.monotonic() + 30
        while not number.endswith(b"\n") and time.monotonic() < deadline:
            ready, _, _ = select.select([read_end], [], [], 0.5)
            if ready:
                chunk = os.read(read_end, 16)
                if not chunk:
                    break
                number += chunk
        os.close(read_end)
        if not number.strip().isdigit():
            errors = self.close()
            raise RuntimeError("Xvfb did not start: " + errors)
        self.display = ":" + number.decode().strip()

    def close(self):
        """Stops the server; returns what it wrote to stderr."""
        if self.process.poll() is None:
            self.process.terminate()
        try:
            errors = self.process.communicate(timeout=10)[1]
        except subprocess.TimeoutExpired:
            self.process.kill()
            errors = self.process.communicate()[1]
        return (errors or b"").decode(errors="replace")


@unittest.skipUnless(HAVE_TOOLS, "needs Xvfb and xdotool")
@unittest.skipUnless(VIEWER_BUILT, "the render_gl plugin was not built (CHOREO_WITH_GLFW=OFF)")
class ViewerTest(TempDirMixin, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.xvfb = VirtualDisplay()
        cls.addClassCleanup(cls.xvfb.close)

    def setUp(self):
        super().setUp()
        self.log = os.path.join(self.tmp, "viewer.log")
        self.stderr_path = os.path.join(self.tmp, "stderr.txt")
        self.proc = None

    def tearDown(self):
        # never leave a window behind, whatever failed
        if self.proc and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        super().tearDown()

    # ---- running the viewer and talking to it ----

    def start(self, *args, scene=SHOWCASE, size="640x360", **env_extra):
        env = dict(os.environ)
        for name in ("CHOREO_PLUGIN_PATH", "WAYLAND_DISPLAY", "CHOREO_VIEWER_EXPAND",
                     "CHOREO_VIEWER_EDITS"):
            env.pop(name, None)
        env.update(DISPLAY=self.xvfb.display, LIBGL_ALWAYS_SOFTWARE="1",
                   CHOREO_VIEWER_LOG=self.log, **env_extra)
        stdout = open(os.path.join(self.tmp, "stdout.txt"), "w")
        stderr = open(self.stderr_path, "w")
        self.addCleanup(stdout.close)
        self.addCleanup(stderr.close)
        self.proc = subprocess.Popen([CHOREO, "view", scene, "--size", size, *args], env=env,
                                     stdout=stdout, stderr=stderr, stdin=subprocess.DEVNULL)

    def edit_outcomes(self):
        """(edit, "taken" or "refused", the rest) of each scripted edit the viewer reported."""
        out = []
        for line in self.stderr_text().splitlines():
            if line.startswith("choreo view: edit '"):
                edit, rest = line[len("choreo view: edit '"):].split("' ", 1)
                verdict, detail = rest.split(": ", 1)
                out.append((edit, verdict, detail))
        return out

    def stderr_text(self):
        with open(self.stderr_path) as f:
            return f.read()

    def diagnostics(self):
        lines = parse_log(self.log)[-8:]
        # long values (a probe of every frame) cut short, so the tail stays readable
        tail = "\n".join(" ".join(f"{k}={v if len(v) < 80 else v[:60] + '...'}"
                                   for k, v in x.items()) for x in lines)
        return f"\nstderr:\n{self.stderr_text()}\nlog tail:\n{tail}"

    def wait_for(self, what, predicate):
        """Polls the log until predicate(lines) holds; fails, with the log and stderr, when the
        viewer exits or WAIT seconds pass first."""
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline:
            lines = parse_log(self.log)
            if lines and predicate(lines):
                return lines
            if self.proc.poll() is not None:
                self.fail(f"the viewer exited ({self.proc.returncode}) before {what}"
                          + self.diagnostics())
            time.sleep(0.05)
        self.fail(f"timed out waiting for {what}" + self.diagnostics())

    def wait_frames(self, n):
        """The log after n more drawn frames (so ImGui has seen where the pointer is)."""
        seen = len(parse_log(self.log))
        return self.wait_for(f"{n} more frames", lambda lines: len(lines) >= seen + n)

    def xdotool(self, *args):
        r = subprocess.run(["xdotool", *args], env=dict(os.environ, DISPLAY=self.xvfb.display),
                           capture_output=True, text=True, timeout=30)
        self.assertEqual(r.returncode, 0, r.stderr)
        return r.stdout

    def screenshot_and_close(self, shot):
        """S writes the screenshot to `shot`; Escape then closes the window cleanly."""
        self.key("s")
        deadline = time.monotonic() + WAIT
        while not os.path.exists(shot) and time.monotonic() < deadline and self.proc.poll() is None:
            time.sleep(0.05)
        self.key("Escape")
        self.assertEqual(self.proc.wait(timeout=WAIT), 0, self.diagnostics())
        self.assertIn("wrote " + shot, self.stderr_text())

    def key(self, name):
        # the window's title starts with "choreo view"; --sync waits until it is mapped
        self.xdotool("search", "--sync", "--name", "^choreo view", "key", name)

    def drag(self, button, *steps):
        """Presses `button` where the pointer is, moves it by each (dx, dy) and releases it."""
        moves = [a for dx, dy in steps for a in ("mousemove_relative", "--", str(dx), str(dy))]
        self.xdotool("mousedown", button, *moves, "mouseup", button)

    # ---- the tests ----

    def test_keys_pause_step_scrub_screenshot_and_quit(self):
        shot = os.path.join(self.tmp, "shot.png")
        self.start("--frames", "5000", "--screenshot", shot)
        # it starts playing: the shown frame advances
        lines = self.wait_for("five playing frames",
                              lambda l: sum(x["playing"] == "1" for x in l) >= 5)
        first = lines[0]
        self.assertEqual(first["current"], "0")
        currents = [int(x["current"]) for x in lines if x["playing"] == "1"]
        self.assertEqual(currents, sorted(currents))
        self.assertGreater(currents[-1], currents[0])

        # Space pauses: playing goes 1 → 0 and the shown frame stops advancing
        self.key("space")
        lines = self.wait_for("five paused frames",
                              lambda l: sum(x["playing"] == "0" for x in l) >= 5)
        states = [x["playing"] for x in lines]
        pause_at = states.index("0")
        self.assertGreater(pause_at, 0)
        self.assertEqual(set(states[pause_at:]), {"0"}, "it started playing again")
        paused = lines[pause_at:]
        self.assertEqual({x["current"] for x in paused}, {paused[0]["current"]})
        self.assertEqual({x["count"] for x in paused}, {paused[0]["count"]})
        held = int(paused[0]["current"])
        self.assertGreater(held, 0)
        shown_first = {}  # frame → the com logged the first time that frame was shown
        for x in lines:
            shown_first.setdefault(int(x["current"]), x["com"])

        # Right steps once while paused: a new newest frame
        self.key("Right")
        lines = self.wait_for("the single step", lambda l: int(l[-1]["current"]) == held + 1)
        self.assertEqual(lines[-1]["playing"], "0")
        self.assertEqual(int(lines[-1]["count"]), held + 2)
        stepped_com = lines[-1]["com"]

        # Left goes back one frame and restores it exactly
        self.key("Left")
        lines = self.wait_for("the step back", lambda l: int(l[-1]["current"]) == held)
        self.assertEqual(lines[-1]["com"], shown_first[held])
        self.assertNotEqual(lines[-1]["com"], stepped_com)

        # Home scrubs to frame 0: the initial state, to the last printed digit
        self.key("Home")
        lines = self.wait_for("the scrub to frame 0", lambda l: l[-1]["current"] == "0")
        last = lines[-1]
        self.assertEqual(last["com"], first["com"])
        self.assertEqual(last["time"], first["time"])
        self.assertEqual(int(last["count"]), held + 2, "scrubbing must keep the timeline")

        self.screenshot_and_close(shot)
        self.assertLess(int(parse_log(self.log)[-1]["frame"]), 5000, "Escape did not close it")

        # the screenshot shows a scene, not a blank or single-colour window
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ResourceWarning)  # read_png leaves its file to the GC
            image = read_png(shot)
        self.assertEqual(image.shape[:2], (360, 640))
        rgb = image[..., :3].reshape(-1, 3)
        self.assertGreater(float(rgb.astype(np.float64).std()), 10.0)
        self.assertGreater(len(np.unique(rgb, axis=0)), 1)

    def test_mouse_orbits_zooms_pans_and_picks_outside_the_panels(self):
        self.start("--frames", "5000", size="1024x600")
        self.wait_for("three frames", lambda l: len(l) >= 3)
        window = self.xdotool("search", "--sync", "--name", "^choreo view").split()[0]
        eye0, target0, picks0 = camera(self.wait_frames(1)[-1])
        free = ("530", "450")  # between the playback panel (left) and the objects panel (right)

        # a left drag orbits about the target: same target, same distance, same height
        self.xdotool("mousemove", "--window", window, *free)
        self.wait_frames(2)
        self.drag("1", (20, 0), (20, 0), (20, 0))
        lines = self.wait_for("the orbit", lambda l: camera(l[-1])[0].tolist() != eye0.tolist())
        eye1, target1, picks1 = camera(lines[-1])
        np.testing.assert_array_equal(target1, target0)
        self.assertAlmostEqual(np.linalg.norm(eye1 - target1), np.linalg.norm(eye0 - target0),
                               places=9)
        self.assertAlmostEqual(eye1[2], eye0[2], places=9)
        self.assertEqual(picks1, picks0, "a drag is not a pick")

        # the wheel zooms towards the target
        self.xdotool("click", "4")
        lines = self.wait_for("the zoom", lambda l: camera(l[-1])[0].tolist() != eye1.tolist())
        eye2, target2, _ = camera(lines[-1])
        self.assertAlmostEqual(np.linalg.norm(eye2 - target2),
                               0.85 * np.linalg.norm(eye1 - target1), places=9)

        # a right drag pans: eye and target move together
        self.xdotool("mousemove", "--window", window, *free)
        self.wait_frames(2)
        self.drag("3", (0, 20), (0, 20))
        lines = self.wait_for("the pan", lambda l: camera(l[-1])[1].tolist() != target2.tolist())
        eye3, target3, _ = camera(lines[-1])
        np.testing.assert_allclose(eye3 - target3, eye2 - target2, rtol=0, atol=1e-9)

        # a click without a drag offers a pick and leaves the camera alone
        self.xdotool("click", "1")
        lines = self.wait_for("the pick", lambda l: camera(l[-1])[2] == picks0 + 1)
        np.testing.assert_array_equal(camera(lines[-1])[0], eye3)

        # over a panel, the mouse belongs to the panel
        self.xdotool("mousemove", "--window", window, "200", "120")
        self.wait_frames(2)
        self.drag("1", (30, 0), (30, 0))
        self.xdotool("click", "4")
        eye4, target4, picks4 = camera(self.wait_frames(3)[-1])
        np.testing.assert_array_equal(eye4, eye3)
        np.testing.assert_array_equal(target4, target3)
        self.assertEqual(picks4, picks0 + 1)
        self.key("Escape")
        self.assertEqual(self.proc.wait(timeout=WAIT), 0, self.diagnostics())

    def test_a_press_an_object_takes_drags_it_and_leaves_the_camera_alone(self):
        scene = os.path.join(self.tmp, "drag_pad.py")
        with open(scene, "w") as f:
            f.write(DRAG_PAD)
        width, height = 1024, 600
        self.start("--frames", "100000", scene=scene, size=f"{width}x{height}",
                   CHOREO_PLUGIN_PATH=os.path.join(BUILD_DIR, "test_plugins", "drag.so"),
                   CHOREO_VIEWER_PROBES="pad.events;pad.press_point;pad.last_point")
        self.wait_for("three frames", lambda l: len(l) >= 3)
        window = self.xdotool("search", "--sync", "--name", "^choreo view").split()[0]
        start = self.wait_frames(1)[-1]

        def events(line):  # clicks, presses, moves, releases the pad heard
            return vector(line["pad.events"]).astype(int).tolist()

        self.assertEqual(events(start), [0, 0, 0, 0])
        # a press on the pad's centre, three moves of 30 px to the right, a release
        px, py = (round(v) for v in pixel_of(start, (0.8, 0.3, 0.0), width, height))
        self.assertTrue(400 < px < 640 and 100 < py < 560, f"the pad is drawn at {px}, {py}, "
                        "not between the panels" + self.diagnostics())
        self.xdotool("mousemove", "--window", window, str(px), str(py))
        self.wait_frames(2)
        self.drag("1", (30, 0), (30, 0), (30, 0))
        lines = self.wait_for("the drag's release", lambda l: events(l[-1])[3] == 1)
        end = lines[-1]
        clicks, presses, moves, releases = events(end)
        self.assertEqual((clicks, presses, releases), (0, 1, 1), self.diagnostics())
        self.assertGreaterEqual(moves, 3, "every pointer move goes to the owner")
        self.assertEqual(int(end["drag_events"]), presses + moves + releases)
        self.assertEqual(end["dragging"], "0")
        # the camera did not orbit: the drag was the pad's
        np.testing.assert_array_equal(vector(end["eye"]), vector(start["eye"]))
        self.assertEqual(int(end["picks"]), 0, "a drag is not a click")
        # the press and the release carried the rays through the pixels under the pointer: one
        # pixel on the ground here is a few millimetres, so 1e-6 m leaves only rounding
        np.testing.assert_allclose(vector(end["pad.press_point"]),
                                   ground_under_pixel(start, px, py, width, height), atol=1e-6)
        np.testing.assert_allclose(vector(end["pad.last_point"]),
                                   ground_under_pixel(start, px + 90, py, width, height), atol=1e-6)

        # a drag that starts off the pad (over the sky) is declined there and orbits the camera
        self.xdotool("mousemove", "--window", window, "530", "40")
        self.wait_frames(2)
        self.drag("1", (20, 0), (20, 0), (20, 0))
        lines = self.wait_for("the orbit",
                              lambda l: vector(l[-1]["eye"]).tolist() != vector(end["eye"]).tolist())
        orbit = lines[-1]
        self.assertEqual(events(orbit), [0, 2, moves, 1], "the pad heard the press only")
        self.assertEqual(int(orbit["drag_events"]), int(end["drag_events"]))
        # a click that no object takes as a press is offered as a click: the pad hears it
        self.xdotool("click", "1")
        lines = self.wait_for("the click", lambda l: int(l[-1]["picks"]) == 1)
        self.wait_frames(1)
        self.assertEqual(events(self.wait_frames(1)[-1]), [1, 3, moves, 1])
        self.key("Escape")
        self.assertEqual(self.proc.wait(timeout=WAIT), 0, self.diagnostics())

    @unittest.skipUnless(not BUILD_DIR or os.path.exists(os.path.join(BUILD_DIR, "plugins",
                                                                      "path_warper.so")),
                         "the path_warper plugin was not built")
    def test_dragging_a_control_point_of_the_path_editor_re_warps_the_walk(self):
        width, height = 1024, 600
        self.start("--frames", "100000", scene=PATH_EDIT, size=f"{width}x{height}",
                   CHOREO_VIEWER_PROBES="editor.control_points;editor.root_path;editor.edits;"
                                        "editor.held;editor.max_target_error")
        self.wait_for("three frames", lambda l: len(l) >= 3)
        window = self.xdotool("search", "--sync", "--name", "^choreo view").split()[0]
        start = self.wait_frames(1)[-1]
        points0 = vector(start["editor.control_points"]).reshape(-1, 2)
        root0 = vector(start["editor.root_path"]).reshape(-1, 2)
        self.assertEqual(points0.shape, (6, 2))
        self.assertEqual(int(float(start["editor.edits"])), 0)

        # grab control point 3 (interior) where it is drawn and drag it 60 px down the screen:
        # towards the camera, across the walk, a bend the legs can follow (a drag along the walk
        # stretches its steps in time mode, past what the legs reach)
        k = 3
        px, py = (round(v) for v in pixel_of(start, (*points0[k], 0.005), width, height))
        self.assertTrue(400 < px < 600 and 80 < py < 560, f"control point {k} is drawn at "
                        f"{px}, {py}, not between the panels" + self.diagnostics())
        self.xdotool("mousemove", "--window", window, str(px), str(py))
        self.wait_frames(2)
        self.drag("1", (0, 20), (0, 20), (0, 20))
        lines = self.wait_for("the edit", lambda l: int(float(l[-1]["editor.edits"])) == 1)
        end = lines[-1]
        # the viewer did not orbit: the press was the editor's, and so was the drag
        np.testing.assert_array_equal(vector(end["eye"]), vector(start["eye"]))
        self.assertEqual(int(float(end["editor.held"])), -1)
        # the point went where the mouse went: it moved exactly as far as the pointer's ground
        # point did, so it sits under the pointer within the pick's tolerance (0.25 m)
        points = vector(end["editor.control_points"]).reshape(-1, 2)
        press = ground_under_pixel(start, px, py, width, height)
        release = ground_under_pixel(start, px, py + 60, width, height)
        np.testing.assert_allclose(points[k] - points0[k], release - press, atol=1e-9)
        self.assertLess(np.linalg.norm(points[k] - release), 0.25)
        others = [i for i in range(6) if i != k]
        np.testing.assert_array_equal(points[others], points0[others])
        # the root path moved the way the drag asked: its ends stay (an interior point of a
        # clamped spline moves neither end nor end tangent), the frame that moved most moved
        # along the drag, by less than the point itself and more than a third of it
        root = vector(end["editor.root_path"]).reshape(-1, 2)
        self.assertEqual(root.shape, root0.shape)
        np.testing.assert_allclose(root[[0, -1]], root0[[0, -1]], atol=1e-9)
        drag = release - press
        unit = drag / np.linalg.norm(drag)
        moved = root - root0
        along = moved @ unit
        i = int(np.argmax(along))
        self.assertGreater(along[i], np.linalg.norm(drag) / 3)
        self.assertLess(along[i], np.linalg.norm(drag))
        self.assertLess(abs(moved[i] @ np.array([-unit[1], unit[0]])), 0.2 * along[i])
        # the release cleaned up: every constrained foot point within 1 mm of its target
        self.assertLessEqual(float(end["editor.max_target_error"]), 1e-3)
        self.key("Escape")
        self.assertEqual(self.proc.wait(timeout=WAIT), 0, self.diagnostics())

    def test_a_fault_pauses_on_the_last_good_frame(self):
        scene = os.path.join(self.tmp, "exploding.py")
        with open(scene, "w") as f:
            f.write(EXPLODING)
        self.start("--frames", "12", scene=scene)
        self.assertEqual(self.proc.wait(timeout=WAIT), 0, self.diagnostics())
        lines = parse_log(self.log)
        self.assertEqual(len(lines), 12)
        states = [x["playing"] for x in lines]
        self.assertEqual(states[0], "1")
        pause_at = states.index("0")
        self.assertEqual(set(states[pause_at:]), {"0"})
        # the picture is a kept frame: its time and state are the ones logged when it was shown
        paused = lines[pause_at:]
        self.assertEqual(len({(x["current"], x["count"], x["time"], x["com"]) for x in paused}), 1)
        shown = {x["current"]: (x["time"], x["com"]) for x in reversed(lines[:pause_at])}
        self.assertEqual((paused[0]["time"], paused[0]["com"]), shown[paused[0]["current"]])
        self.assertEqual(int(paused[0]["current"]), int(paused[0]["count"]) - 1)

    def test_record_list_edits_go_through_the_kernel_and_the_panel_shows_them(self):
        scene = os.path.join(self.tmp, "animated.py")
        with open(scene, "w") as f:
            f.write(ANIMATED)
        shot = os.path.join(self.tmp, "panel.png")
        edits = ["drive.animation+",              # a copy of the last record
                 "drive.animation[2].time=1.5",   # a field, the whole list set again
                 "drive.animation[0].m0=500",     # out of m0's range [-100, 100]: refused
                 "drive.animation[1]-",           # remove the middle record
                 "drive.animation[0]-", "drive.animation[0]-",
                 "drive.animation+",              # to an empty list: the schema's defaults
                 "drive.bogus=1", "drive.animation[0].joints=2"]  # the edit itself is wrong
        self.start("--frames", "100000", "--screenshot", shot, scene=scene, size="1024x700",
                   CHOREO_VIEWER_EXPAND="drive.animation", CHOREO_VIEWER_EDITS=";".join(edits))
        # one edit per frame from the third; then the panel keeps drawing
        self.wait_for("the edits", lambda l: len(self.edit_outcomes()) == len(edits))
        after = len(parse_log(self.log))
        self.wait_for("30 frames after the edits", lambda l: len(l) >= after + 30)
        outcomes = self.edit_outcomes()
        self.assertEqual([e for e, _, _ in outcomes], edits)
        self.assertEqual([v for _, v, _ in outcomes],
                         ["taken", "taken", "refused", "taken", "taken", "taken", "taken",
                          "refused", "refused"],
                         self.diagnostics())

        def records(detail):
            name, value = detail.split(" = ", 1)
            self.assertEqual(name, "animation")
            return ast.literal_eval(value)

        added = records(outcomes[0][2])
        self.assertEqual(len(added), 3)
        self.assertEqual(added[2], added[1])
        moved = records(outcomes[1][2])
        self.assertEqual([r["time"] for r in moved], [0, 1, 1.5])
        self.assertEqual(moved[2]["pose"], [-0.4, 0.5])
        # the kernel's refusal names the object, the field, the value and the range
        self.assertIn("'drive'", outcomes[2][2])
        self.assertIn("'animation'[0].m0 = 500 is out of range [-100, 100]", outcomes[2][2])
        removed = records(outcomes[3][2])
        self.assertEqual([r["time"] for r in removed], [0, 1.5])
        self.assertEqual(removed[0]["m0"], 0, "the refused value must not have been kept")
        self.assertEqual(records(outcomes[5][2]), [])
        default = records(outcomes[6][2])
        self.assertEqual(len(default), 1)
        self.assertEqual((default[0]["time"], default[0]["duration"], default[0]["transition"],
                          default[0]["pose"]), (0, 1, "hermite", []))
        self.assertIn("names no parameter 'bogus' of an object 'drive'", outcomes[7][2])
        self.assertIn("names no REAL or INT field 'joints' of parameter 'animation'",
                      outcomes[8][2])
        # the refusal was kept, and shown under the list, until the next value was taken
        log = parse_log(self.log)
        counts = [int(x["refusals"]) for x in log]
        self.assertIn(1, counts)
        self.assertEqual(counts[-1], 0)
        self.assertEqual({x["playing"] for x in log}, {"1"})

        # the screenshot shows the scene and, on the right, the objects panel over it
        self.screenshot_and_close(shot)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ResourceWarning)
            image = read_png(shot)[..., :3].astype(np.float64)
        self.assertEqual(image.shape[:2], (700, 1024))
        panel = image[60:540, 680:1000]   # inside the 360 px wide panel, 10 px from the right
        sky = image[600:690, 420:620]     # below the arm, between the panels
        self.assertLess(panel.mean(), sky.mean() - 60.0, "no dark panel over the light sky")
        self.assertGreater(panel.std(), 10.0, "the panel holds no text or widgets")

    def test_frames_closes_the_window_by_itself(self):
        self.start("--frames", "4")
        self.assertEqual(self.proc.wait(timeout=WAIT), 0, self.diagnostics())
        lines = parse_log(self.log)
        self.assertEqual([x["frame"] for x in lines], ["1", "2", "3", "4"])
        # playing from the start: each drawn frame shows the next world frame
        self.assertEqual([x["current"] for x in lines], ["0", "1", "2", "3"])
        self.assertEqual({x["playing"] for x in lines}, {"1"})


if __name__ == "__main__":
    unittest.main()
