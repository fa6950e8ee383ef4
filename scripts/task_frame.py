"""Render one frame of a dm_control task to PNG (the README's picture of ``tasks.load``).

Usage: ``PYTHONPATH=. python3 scripts/task_frame.py OUT.png [--task ice_crossing] [--camera top]``

The PNG is written with zlib alone (no imaging library needed).
"""
from __future__ import annotations

import argparse
import os
import struct
import sys
import zlib

os.environ.setdefault("MUJOCO_GL", "osmesa")

import numpy as np  # noqa: E402


def write_png(path: str, rgb: np.ndarray) -> None:
    """Write an (H, W, 3) uint8 image as an 8-bit RGB PNG."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[row].tobytes() for row in range(h))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
    with open(path, "wb") as f:
        f.write(png)


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("out")
    ap.add_argument("--task", default="ice_crossing")
    ap.add_argument("--camera", default="top", choices=("top", "follow"))
    ap.add_argument("--steps", type=int, default=60, help="control steps driving forward before the frame")
    args = ap.parse_args(argv)
    import tasks
    env = tasks.load("grid_nav", args.task, task_kwargs={"random": 0})
    env.reset()
    for _ in range(args.steps):
        env.step([6.0, 6.0])
    frame = env.physics.render(height=240, width=320, camera_id=args.camera)
    env.close()
    write_png(args.out, frame)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
