"""Canvas: 2D drawing on an (H, W) uint16 RGB565 framebuffer (the GL context's own, or any array),
clipped to the framebuffer and a clip rectangle, recording the dirty rectangles it touched."""
from __future__ import annotations

import math
from contextlib import contextmanager
from typing import Iterator

import numpy as np

from tinygl.draw2d import raster
from tinygl.draw2d.colors import as565
from tinygl.draw2d.font import Font, builtin
from tinygl.draw2d.rect import DirtyRegion, Rect

COORD_LIMIT = 1 << 24          # |coordinate| bound: keeps every integer product of the kernels in int64
ALIGNS = ("left", "center", "right")
VALIGNS = ("top", "middle", "baseline", "bottom")


def coord(v) -> int:
    """A coordinate as an int (floats round half up); a clear error for NaN, inf or absurd values."""
    if isinstance(v, (int, np.integer)):
        iv = int(v)
    else:
        try:
            f = float(v)
        except (TypeError, ValueError):
            raise TypeError("coordinate must be a number, got %r" % (v,)) from None
        if not math.isfinite(f):
            raise ValueError("coordinate must be finite, got %r" % (v,))
        iv = math.floor(f + 0.5) if abs(f) < COORD_LIMIT else COORD_LIMIT
    if not -COORD_LIMIT < iv < COORD_LIMIT:
        raise ValueError("coordinate %r outside +-%d" % (v, COORD_LIMIT))
    return iv


def _bbox_rect(b) -> Rect:
    x0, y0, x1, y1 = b
    return Rect(x0, y0, max(0, x1 - x0 + 1), max(0, y1 - y0 + 1))


class Canvas:
    """2D drawing on an RGB565 framebuffer.

    ``target`` is an (H, W) uint16 array or a tinygl context (its framebuffer: 2D after
    ``drawArrays`` lands on the same frame). Every call draws only inside the clip rectangle
    (itself inside the framebuffer), adds the pixels' bounding rectangle to ``dirty`` and returns it.
    Colours are RGB565 ints or 8-bit (r, g, b) tuples; coordinates are pixels, row 0 at the top.
    """

    def __init__(self, target) -> None:
        fb = getattr(getattr(target, "default_framebuffer", None), "color", target)
        if not isinstance(fb, np.ndarray) or fb.dtype != np.uint16 or fb.ndim != 2:
            raise TypeError("Canvas needs an (H, W) uint16 RGB565 array or a tinygl context, got %r"
                            % (getattr(fb, "dtype", type(fb)),))
        if not fb.flags.writeable:
            raise ValueError("the framebuffer array is read-only")
        self.fb = fb
        self.height, self.width = fb.shape
        self.bounds = Rect(0, 0, self.width, self.height)
        self._clip = self.bounds
        self.dirty = DirtyRegion()

    # -- clip and dirty bookkeeping ------------------------------------------------------------
    @property
    def clip(self) -> Rect:
        """Where drawing lands: a rectangle inside the framebuffer (maybe empty)."""
        return self._clip

    def set_clip(self, x=None, y: int = 0, w: int = 0, h: int = 0) -> Rect:
        """Clip to (x, y, w, h) within the framebuffer; ``set_clip()`` or ``set_clip(None)`` clears it."""
        if x is None:
            self._clip = self.bounds
        else:
            if isinstance(x, tuple):
                x, y, w, h = x
            self._clip = Rect(coord(x), coord(y), coord(w), coord(h)).intersect(self.bounds)
        return self._clip

    @contextmanager
    def clipped(self, x: int, y: int, w: int, h: int) -> Iterator[Rect]:
        """Within the block, drawing is clipped to (x, y, w, h) and the current clip; restored after."""
        saved = self._clip
        self._clip = saved.intersect(Rect(coord(x), coord(y), coord(w), coord(h)))
        try:
            yield self._clip
        finally:
            self._clip = saved

    def _cl(self) -> tuple[int, int, int, int]:
        c = self._clip
        return c.x, c.y, c.right - 1, c.bottom - 1

    def _touch(self, r: Rect) -> Rect:
        if r.empty:
            return Rect(r.x, r.y, 0, 0)
        self.dirty.add(r)
        return r

    def _touch_bbox(self, b) -> Rect:
        return self._touch(_bbox_rect(b))

    def take_dirty(self) -> list[Rect]:
        """The rectangles drawn into since the last call (for ``display.show(fb, dirty=...)``)."""
        return self.dirty.take()

    # -- fills ------------------------------------------------------------------------------------
    def fill_rect(self, x, y, w, h, color) -> Rect:
        """Fill columns x..x+w-1, rows y..y+h-1."""
        r = Rect(coord(x), coord(y), coord(w), coord(h)).intersect(self._clip)
        if not r.empty:
            self.fb[r.y:r.bottom, r.x:r.right] = as565(color)
        return self._touch(r)

    def clear(self, color=0) -> Rect:
        """Fill the whole clip rectangle."""
        c = self._clip
        return self.fill_rect(c.x, c.y, c.w, c.h, color)

    def pixel(self, x, y, color) -> Rect:
        return self.fill_rect(x, y, 1, 1, color)

    def hline(self, x, y, w, color) -> Rect:
        """A horizontal run of w pixels from (x, y) rightwards."""
        return self.fill_rect(x, y, w, 1, color)

    def vline(self, x, y, h, color) -> Rect:
        """A vertical run of h pixels from (x, y) downwards."""
        return self.fill_rect(x, y, 1, h, color)

    def rect(self, x, y, w, h, color, width: int = 1) -> Rect:
        """The outline of (x, y, w, h), ``width`` pixels thick, inside the rectangle."""
        x, y, w, h, t = coord(x), coord(y), coord(w), coord(h), coord(width)
        if w <= 0 or h <= 0 or t <= 0:
            return Rect(x, y, 0, 0)
        if 2 * t >= w or 2 * t >= h:
            return self.fill_rect(x, y, w, h, color)
        out = self.fill_rect(x, y, w, t, color)
        out = out.union(self.fill_rect(x, y + h - t, w, t, color))
        out = out.union(self.fill_rect(x, y + t, t, h - 2 * t, color))
        return out.union(self.fill_rect(x + w - t, y + t, t, h - 2 * t, color))

    def _round_spans(self, w: int, h: int, r: int) -> np.ndarray:
        """Per row of a w x h rounded rectangle of corner radius r: the inset from each side."""
        inset = np.zeros(h, np.int64)
        if r > 0:
            ext = raster.circle_extent(r)
            top = r - ext[r - np.arange(r)]          # rows 0..r-1: offsets r..1 from the corner centre
            inset[:r] = top
            inset[h - r:] = top[::-1]
        return inset

    def fill_round_rect(self, x, y, w, h, radius, color) -> Rect:
        """A filled rectangle with corners rounded by midpoint quarter circles of ``radius``."""
        x, y, w, h = coord(x), coord(y), coord(w), coord(h)
        if w <= 0 or h <= 0:
            return Rect(x, y, 0, 0)
        r = max(0, min(coord(radius), (min(w, h) - 1) // 2))
        inset = self._round_spans(w, h, r)
        b = raster.fill_spans(self.fb, y, x + inset, x + w - 1 - inset, as565(color), *self._cl())
        return self._touch_bbox(b)

    def _corner_points(self, cx0: int, cy0: int, cx1: int, cy1: int, r: int) -> tuple[np.ndarray, np.ndarray]:
        """Outline pixels of four midpoint quarter circles centred on the corners (cx0, cy0)..(cx1, cy1)."""
        px, py = raster.midpoint_circle_octant(r)
        qx, qy = np.concatenate([px, py]), np.concatenate([py, px])          # one quadrant, both octants
        xs = np.concatenate([cx1 + qx, cx0 - qx, cx0 - qx, cx1 + qx])
        ys = np.concatenate([cy1 + qy, cy1 + qy, cy0 - qy, cy0 - qy])
        return xs, ys

    def round_rect(self, x, y, w, h, radius, color) -> Rect:
        """The one-pixel outline of ``fill_round_rect``'s shape."""
        x, y, w, h = coord(x), coord(y), coord(w), coord(h)
        if w <= 0 or h <= 0:
            return Rect(x, y, 0, 0)
        r = max(0, min(coord(radius), (min(w, h) - 1) // 2))
        if r == 0:
            return self.rect(x, y, w, h, color)
        c = as565(color)
        out = self.hline(x + r, y, w - 2 * r, c).union(self.hline(x + r, y + h - 1, w - 2 * r, c))
        out = out.union(self.vline(x, y + r, h - 2 * r, c)).union(self.vline(x + w - 1, y + r, h - 2 * r, c))
        xs, ys = self._corner_points(x + r, y + r, x + w - 1 - r, y + h - 1 - r, r)
        return out.union(self._touch_bbox(raster.plot_points(self.fb, xs, ys, c, *self._cl())))

    def circle(self, cx, cy, radius, color) -> Rect:
        """The midpoint circle of ``radius`` around (cx, cy), one pixel wide."""
        cx, cy, r = coord(cx), coord(cy), coord(radius)
        if r < 0:
            return Rect(cx, cy, 0, 0)
        xs, ys = self._corner_points(cx, cy, cx, cy, r)
        return self._touch_bbox(raster.plot_points(self.fb, xs, ys, as565(color), *self._cl()))

    def fill_circle(self, cx, cy, radius, color) -> Rect:
        """The disc whose rows span exactly the midpoint circle's outline."""
        cx, cy, r = coord(cx), coord(cy), coord(radius)
        if r < 0:
            return Rect(cx, cy, 0, 0)
        ext = raster.circle_extent(r)
        half = np.concatenate([ext[::-1], ext[1:]])
        return self._touch_bbox(raster.fill_spans(self.fb, cy - r, cx - half, cx + half, as565(color), *self._cl()))

    # -- lines --------------------------------------------------------------------------------------
    def line(self, x0, y0, x1, y1, color) -> Rect:
        """Bresenham's line, both end points included."""
        b = raster.bresenham_line(self.fb, coord(x0), coord(y0), coord(x1), coord(y1), as565(color), *self._cl())
        return self._touch_bbox(b)

    # -- text -----------------------------------------------------------------------------------------
    @staticmethod
    def font(font: "Font | str | None") -> Font:
        """A Font, or a built-in one by name ('small', 'medium', 'large'; None is 'medium')."""
        if font is None:
            return builtin("medium")
        if isinstance(font, str):
            return builtin(font)
        if not isinstance(font, Font):
            raise TypeError("font must be a Font or a built-in font name, got %r" % (font,))
        return font

    def text_size(self, text: str, font: "Font | str | None" = None) -> tuple[int, int]:
        """(width, height) in pixels of ``text`` in ``font``; lines split at '\\n'."""
        return self.font(font).size(str(text))

    def text_box(self, x, y, text: str, font: "Font | str | None" = None, align: str = "left",
                 valign: str = "top") -> Rect:
        """The rectangle ``text`` would occupy (line boxes, advance widths), without drawing it."""
        f = self.font(font)
        if align not in ALIGNS:
            raise ValueError("align must be one of %s, got %r" % (ALIGNS, align))
        if valign not in VALIGNS:
            raise ValueError("valign must be one of %s, got %r" % (VALIGNS, valign))
        x, y = coord(x), coord(y)
        w, h = f.size(str(text))
        left = x - {"left": 0, "center": w // 2, "right": w}[align]
        top = y - {"top": 0, "middle": h // 2, "baseline": f.ascent, "bottom": h}[valign]
        return Rect(left, top, w, h)

    def text(self, x, y, text: str, color, font: "Font | str | None" = None, align: str = "left",
             valign: str = "top", bg=None) -> Rect:
        """Draw ``text`` antialiased with (x, y) its anchor: ``align`` left/center/right edge,
        ``valign`` top/middle/baseline (of the first line)/bottom. Each line of a multi-line text
        is aligned on its own. ``bg``: fill the text's box first (labels redrawn in place)."""
        f = self.font(font)
        text = str(text)
        box = self.text_box(x, y, text, f, align, valign)
        out = self.fill_rect(*box, bg) if bg is not None else Rect(box.x, box.y, 0, 0)
        c = as565(color)
        for n, line in enumerate(text.split("\n")):
            lw = f.measure(line)
            lx = {"left": box.x, "center": box.x + (box.w - lw) // 2, "right": box.right - lw}[align]
            b = raster.draw_glyphs(self.fb, f.atlas, f.table, f.glyph_numbers(line), lx, box.y + n * f.height,
                                   c, *self._cl())
            out = out.union(self._touch_bbox(b))
        return out
