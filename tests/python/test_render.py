"""Rendered runs through the host app: videos, frame folders and stills from the ray tracer, and
the clear refusals of bad render options (the simulation's recording survives a failed render)."""

import os
import stat
import subprocess
import unittest

import choreo
from helpers import SOURCE_DIR, TempDirMixin, run_choreo, write_scene

SCENE = ("import choreo\nworld = choreo.World(dt=0.01)\n"
         "world.add('choreo.particles.spring_chain', masses=5)\nworld.run(until=1.0)\n")


class RenderTest(TempDirMixin, unittest.TestCase):
    def scene(self):
        return write_scene(self.tmp, SCENE)

    def test_video_has_one_frame_per_tick_and_a_still(self):
        video = os.path.join(self.tmp, "run.mp4")
        still = os.path.join(self.tmp, "end.png")
        r = run_choreo("run", self.scene(), "--render", video, "--still", still, "--size", "64x48",
                       "--fps", "10", "--samples", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("11 frames, 64x48", r.stderr)  # t = 0, 0.1, ..., 1.0
        probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                                "-show_entries", "stream=nb_read_frames,width,height", "-of", "csv=p=0", video],
                               capture_output=True, text=True)
        self.assertEqual(probe.stdout.strip(), "64,48,11")
        with open(still, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_frames_folder(self):
        frames = os.path.join(self.tmp, "frames") + "/"
        r = run_choreo("run", self.scene(), "--render", frames, "--size", "32x32", "--fps", "5",
                       "--samples", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(frames)), [f"frame_{i:05d}.png" for i in range(6)])

    def test_unknown_extension(self):
        r = run_choreo("run", self.scene(), "--render", os.path.join(self.tmp, "out.avi"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown output type '.avi'; use a video (.mp4, .mkv, .webm, .mov)", r.stderr)

    def test_unwritable_output(self):
        r = run_choreo("run", self.scene(), "--render", "/nonexistent-dir/out.mp4")
        self.assertEqual(r.returncode, 2)
        self.assertIn("cannot write '/nonexistent-dir/out.mp4': folder '/nonexistent-dir' does not exist", r.stderr)

    def test_absurd_size(self):
        r = run_choreo("run", self.scene(), "--render", os.path.join(self.tmp, "a.png"), "--size", "100000x10")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--size 100000x10 is out of range: each side must be 16 to 8192 pixels", r.stderr)
        r = run_choreo("run", self.scene(), "--render", os.path.join(self.tmp, "a.png"), "--size", "big")
        self.assertIn("is not WIDTHxHEIGHT", r.stderr)

    def test_ffmpeg_missing(self):
        empty = os.path.join(self.tmp, "bin")
        os.makedirs(empty)
        r = run_choreo("run", self.scene(), "--render", os.path.join(self.tmp, "v.mp4"), env={"PATH": empty})
        self.assertEqual(r.returncode, 2)
        self.assertIn("needs ffmpeg, which is not installed (apt-get install ffmpeg)", r.stderr)

    def test_failed_rendering_keeps_the_recording(self):
        # an "ffmpeg" that quits at once: writing frames to it fails mid-run
        fake = os.path.join(self.tmp, "bin")
        os.makedirs(fake)
        with open(os.path.join(fake, "ffmpeg"), "w") as f:
            f.write("#!/bin/sh\nexit 0\n")
        os.chmod(os.path.join(fake, "ffmpeg"), stat.S_IRWXU)
        rec = os.path.join(self.tmp, "run.chrec")
        r = run_choreo("run", self.scene(), "--record", rec, "--render", os.path.join(self.tmp, "v.mp4"),
                       "--size", "320x240", "--samples", "1",
                       env={"PATH": fake + ":" + os.environ.get("PATH", "")})
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("rendering failed", r.stderr)
        self.assertIn("the simulation ran to its end and its recording is complete", r.stderr)
        self.assertEqual(len(choreo.load(rec)["time"]), 101)

    def test_view_without_display_suggests_render(self):
        env = {"DISPLAY": "", "WAYLAND_DISPLAY": ""}
        r = run_choreo("view", os.path.join(SOURCE_DIR, "scenes", "showcase.py"), env=env)
        self.assertEqual(r.returncode, 2)
        self.assertIn("choreo run", r.stderr)
        self.assertIn("--render", r.stderr)

    def test_camera_settings_are_validated(self):
        scene = write_scene(self.tmp, "import choreo\nw = choreo.World()\nw.camera(follow='nobody')\n")
        r = run_choreo("run", scene)
        self.assertEqual(r.returncode, 1)
        self.assertIn("no object named 'nobody'", r.stderr)


if __name__ == "__main__":
    unittest.main()
