"""Text as coverage bitmaps: a Font is a strip of antialiased glyphs (one line high) plus per-glyph
metrics; the built-in fonts are pre-rendered in tinygl/draw2d/fontdata.py, any TrueType/OpenType
file renders through Pillow's FreeType binding at run time."""
from __future__ import annotations

import base64
import zlib
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

RUN_CACHE = 1024     # strings whose glyph runs a font keeps (dashboards redraw the same labels)
CHARSET = "".join(chr(c) for c in range(32, 127)) + "\u00b0\u00b1\u00b5"   # ASCII, degree, plus-minus, micro


@dataclass(frozen=True, eq=False)
class Font:
    """Glyph coverage (0..255) in one (height, total width) strip; a glyph is columns
    x..x+w-1 of the strip, drawn ``bearing`` pixels right of the pen, which then moves ``advance``."""
    name: str
    ascent: int                  # pixels from the line's top to the baseline
    descent: int                 # pixels from the baseline to the line's bottom
    atlas: np.ndarray            # (height, total width) uint8
    index: dict                  # char -> glyph number
    table: np.ndarray            # (glyphs, 4) int64: strip x, width, bearing, advance
    _runs: dict = field(default_factory=dict, repr=False)     # text -> (glyph numbers, width): labels repeat

    @property
    def height(self) -> int:
        """Line height in pixels."""
        return self.ascent + self.descent

    def _run(self, text: str) -> tuple[np.ndarray, int]:
        run = self._runs.get(text)
        if run is None:
            q = self.index.get("?", 0)
            glyphs = np.array([self.index.get(ch, q) for ch in text], np.int64)
            glyphs.flags.writeable = False
            run = (glyphs, int(self.table[glyphs, 3].sum()))
            if len(self._runs) >= RUN_CACHE:
                self._runs.clear()
            self._runs[text] = run
        return run

    def glyph_numbers(self, text: str) -> np.ndarray:
        """Glyph number of each character (read-only); characters the font lacks show as '?'."""
        return self._run(text)[0]

    def measure(self, text: str) -> int:
        """Width in pixels of one line of ``text`` (the sum of the advances)."""
        return self._run(text)[1]

    def size(self, text: str) -> tuple[int, int]:
        """(width, height) of ``text``, lines split at '\\n'."""
        lines = text.split("\n")
        return max(self.measure(s) for s in lines), self.height * len(lines)

    @classmethod
    def from_pillow(cls, pil_font, name: str, charset: str = CHARSET) -> "Font":
        """Render ``charset`` with a Pillow FreeTypeFont (antialiased, FreeType's hinting)."""
        from PIL import Image, ImageDraw

        ascent, descent = pil_font.getmetrics()
        height = ascent + descent
        strips, table, x = [], [], 0
        for ch in charset:
            x0, _, x1, _ = pil_font.getbbox(ch, anchor="la")
            w = max(0, x1 - x0)
            img = Image.new("L", (max(1, w), height), 0)
            if w:
                ImageDraw.Draw(img).text((-x0, 0), ch, font=pil_font, fill=255, anchor="la")
            strips.append(np.asarray(img, np.uint8)[:, :w])
            table.append((x, w, x0, int(round(pil_font.getlength(ch)))))
            x += w
        atlas = np.ascontiguousarray(np.concatenate(strips, axis=1))
        return cls(name, ascent, descent, atlas, {ch: i for i, ch in enumerate(charset)},
                   np.array(table, np.int64).reshape(-1, 4))

    @classmethod
    def from_truetype(cls, path: str, size: int, charset: str = CHARSET) -> "Font":
        """A font from a TrueType/OpenType file at ``size`` pixels (the em), rendered by Pillow."""
        from PIL import ImageFont

        if not (isinstance(size, int) and 1 <= size <= 512):
            raise ValueError("font size must be an int in 1..512 pixels, got %r" % (size,))
        return cls.from_pillow(ImageFont.truetype(path, size), "%s@%d" % (path, size), charset)

    def to_record(self) -> dict:
        """This font as plain data (what fontdata.py stores)."""
        return dict(name=self.name, ascent=self.ascent, descent=self.descent,
                    charset="".join(self.index), table=self.table.tolist(), shape=list(self.atlas.shape),
                    atlas=base64.b64encode(zlib.compress(self.atlas.tobytes(), 9)).decode("ascii"))

    @classmethod
    def from_record(cls, rec: dict) -> "Font":
        atlas = np.frombuffer(zlib.decompress(base64.b64decode(rec["atlas"])), np.uint8).reshape(rec["shape"])
        return cls(rec["name"], rec["ascent"], rec["descent"], atlas,
                   {ch: i for i, ch in enumerate(rec["charset"])}, np.array(rec["table"], np.int64).reshape(-1, 4))


@lru_cache(maxsize=None)
def builtin(name: str) -> Font:
    """A built-in font by name ('small', 'medium', 'large'; see fontdata.FONTS)."""
    from tinygl.draw2d import fontdata

    if name not in fontdata.FONTS:
        raise ValueError("no built-in font %r (have %s)" % (name, ", ".join(sorted(fontdata.FONTS))))
    return Font.from_record(fontdata.FONTS[name])
