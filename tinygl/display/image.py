"""ImageDisplay: frames as PNG files (one per show) and an animated GIF, for docs and CI artefacts."""
from __future__ import annotations

import time
from pathlib import Path

from PIL import Image

from tinygl.color import to_image
from tinygl.display.base import Display
from tinygl.link.encoder import as_frame


class ImageDisplay(Display):
    """Writes ``DIR/frame_00000.png``... per show() and, on close, ``DIR/animation.gif``."""

    def __init__(self, directory: str | Path, width: int = 240, height: int = 240, *, gif: bool = True,
                 png: bool = True, frame_ms: int = 50, zoom: int = 1) -> None:
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.width, self.height = int(width), int(height)
        self.gif, self.png, self.frame_ms, self.zoom = gif, png, int(frame_ms), int(zoom)
        self.frame_no = 0
        self._frames: list[Image.Image] = []
        self._closed = False

    def show(self, fb, dirty=None) -> dict:
        """Write the whole frame (a dirty hint changes nothing: every PNG is complete)."""
        if self._closed:
            raise ValueError("ImageDisplay is closed")
        t0 = time.perf_counter()
        img = to_image(as_frame(fb, self.width, self.height), self.zoom)
        path = self.directory / ("frame_%05d.png" % self.frame_no)
        if self.png:
            img.save(path)
        if self.gif:
            self._frames.append(img)
        self.frame_no += 1
        return dict(bytes_sent=path.stat().st_size if self.png else 0, rects=1,
                    encode_ms=(time.perf_counter() - t0) * 1e3, retransmits=0, status="unchecked",
                    frame=self.frame_no, path=str(path) if self.png else None)

    @property
    def gif_path(self) -> Path:
        return self.directory / "animation.gif"

    def close(self) -> None:
        """Write the animated GIF (adaptive palette per frame, looping) of everything shown."""
        if self._closed:
            return
        self._closed = True
        if self.gif and self._frames:
            first, *rest = self._frames
            first.save(self.gif_path, save_all=True, append_images=rest, duration=self.frame_ms, loop=0,
                       optimize=False)
        self._frames = []
