"""Capture what the simulated glass shows: a PNG per completed frame plus DIR/frames.jsonl, and GIFs.

Each JSON line is {"frame": n, "crc32": c} with n the frame number of the device's FRAME_DONE and
c the CRC-32 of the glass's RGB565 pixels as little-endian uint16, row 0 at the top — the bytes
tinygl.frame_crc32 hashes, so a host can compare it with its own framebuffer.
"""
from __future__ import annotations

import json
from pathlib import Path

from PIL import Image

from tinygl.hostsim.board import SimBoard
from tinygl.color import to_image


class FrameCapture:
    """Writes DIR/frame_NNNNNN.png and appends to DIR/frames.jsonl after every frame the board completes."""

    def __init__(self, board: SimBoard, directory: str | Path, *, png: bool = True) -> None:
        self.board = board
        self.dir = Path(directory)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.png = png
        self.count = 0
        board.frame_listeners.append(self.on_frame)

    def on_frame(self, frame_no: int, status: int) -> None:
        from tinygl.gl.framebuffer import frame_crc32   # here: the GL package loads numba, hostsim needs it not
        glass = self.board.glass()
        crc = frame_crc32(glass)
        if self.png:
            to_image(glass).save(self.dir / f"frame_{frame_no:06d}.png")
        with open(self.dir / "frames.jsonl", "a") as f:
            f.write(json.dumps({"frame": frame_no, "crc32": crc}) + "\n")
        self.count += 1


class GifRecorder:
    """Collects glass snapshots with their simulated times and writes an animated GIF."""

    def __init__(self, board: SimBoard, *, zoom: int = 1, on_frames: bool = True) -> None:
        self.board = board
        self.zoom = zoom
        self.frames: list[tuple[int, Image.Image]] = []
        if on_frames:
            board.frame_listeners.append(lambda n, s: self.snapshot())

    def snapshot(self) -> None:
        self.frames.append((self.board.clock.now_us, to_image(self.board.glass(), self.zoom)))

    def save(self, path: str | Path) -> bool:
        """Write the GIF (frame durations from simulated time, at least 20 ms); False if empty."""
        if not self.frames:
            return False
        times = [t for t, _ in self.frames]
        durations = [max(20, (b - a) // 1000) for a, b in zip(times, times[1:])] + [100]
        first, *rest = [img for _, img in self.frames]
        first.save(path, save_all=True, append_images=rest, duration=durations, loop=0)
        return True
