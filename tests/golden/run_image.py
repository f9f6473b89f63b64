"""Golden image: renders a scene's final frame through the host app and compares it with the
stored PNG by PSNR (>= 40 dB passes). CHOREO_UPDATE_GOLDEN=1 rewrites the stored image:

    CHOREO_UPDATE_GOLDEN=1 ctest --preset golden -R image

Commit the new image with a [GOLDEN] entry in docs/CHANGES.md saying why the picture moved.
"""

import argparse
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

import numpy as np


def read_png(path):
    """An 8-bit RGB or RGBA, non-interlaced PNG as an H x W x C uint8 array."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path} is not a PNG file")
    pos, idat, width = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or color not in (2, 6) or interlace:
                sys.exit(f"{path}: only 8-bit RGB/RGBA non-interlaced PNGs are read here")
            channels = 3 if color == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    out = np.zeros((height, stride), dtype=np.int32)
    prev = np.zeros(stride, dtype=np.int32)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=y * (stride + 1) + 1).astype(np.int32)
        cur = np.zeros(stride, dtype=np.int32)
        for x in range(stride):
            a = cur[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if f == 0:
                pred = 0
            elif f == 1:
                pred = a
            elif f == 2:
                pred = b
            elif f == 3:
                pred = (a + b) // 2
            else:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            cur[x] = (line[x] + pred) & 0xFF
        out[y] = cur
        prev = cur
    return out.reshape(height, width, channels).astype(np.uint8)


def psnr(a, b):
    mse = np.mean((a[..., :3].astype(np.float64) - b[..., :3].astype(np.float64)) ** 2)
    return math.inf if mse == 0 else 10 * math.log10(255.0 ** 2 / mse)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--choreo", required=True)
    p.add_argument("--scene", required=True)
    p.add_argument("--image", required=True)
    p.add_argument("--size", default="320x180")
    p.add_argument("--min-psnr", type=float, default=40.0)
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        got_path = os.path.join(tmp, "frame.png")
        r = subprocess.run([a.choreo, "run", a.scene, "--quiet", "--render", got_path, "--size", a.size,
                            "--samples", "4"], capture_output=True, text=True, stdin=subprocess.DEVNULL)
        if r.returncode != 0:
            sys.exit(f"render failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
        if os.environ.get("CHOREO_UPDATE_GOLDEN") == "1":
            shutil.copyfile(got_path, a.image)
            print(f"updated {a.image}")
            return
        if not os.path.exists(a.image):
            sys.exit(f"no golden image at {a.image}; run with CHOREO_UPDATE_GOLDEN=1 to create it")
        got, want = read_png(got_path), read_png(a.image)
        if got.shape != want.shape:
            sys.exit(f"image is {got.shape}, the golden one {want.shape}")
        value = psnr(got, want)
        # a frame of one colour must not pass: the golden image itself has structure
        if want[..., :3].std() < 10:
            sys.exit("the golden image is nearly uniform; regenerate it")
        print(f"PSNR {value:.1f} dB against {os.path.basename(a.image)} (need {a.min_psnr})")
        if value < a.min_psnr:
            sys.exit(f"golden image mismatch: PSNR {value:.1f} dB < {a.min_psnr} dB")


if __name__ == "__main__":
    main()
