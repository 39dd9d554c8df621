"""Canvas: 2D drawing on an (H, W) uint16 RGB565 framebuffer (the GL context's own, or any array),
clipped to the framebuffer and a clip rectangle, recording the dirty rectangles it touched."""
from __future__ import annotations

import math
from contextlib import contextmanager
from functools import lru_cache
from typing import Iterator

import numpy as np

from tinygl.color import to_image
from tinygl.draw2d import geometry, raster
from tinygl.draw2d.colors import as565
from tinygl.draw2d.font import Font, builtin
from tinygl.draw2d.image import Sprite
from tinygl.draw2d.rect import DirtyRegion, Rect

COORD_LIMIT = 1 << 24          # |coordinate| bound: keeps every integer product of the kernels in int64
ALIGNS = ("left", "center", "right")
VALIGNS = ("top", "middle", "baseline", "bottom")
AA_SUBROWS = 8                 # sample rows per pixel row of antialiased fills (horizontal coverage is exact)


def coord(v) -> int:
    """A coordinate as an int (floats round half up); a clear error for NaN, inf or absurd values."""
    if type(v) is int and -COORD_LIMIT < v < COORD_LIMIT:      # the common case, first
        return v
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
        if r.w <= 0 or r.h <= 0:
            return Rect(r.x, r.y, 0, 0)
        self.dirty.add(r)
        return r

    def _touch_bbox(self, b) -> Rect:
        x0, y0, x1, y1 = b
        if x1 < x0 or y1 < y0:
            return Rect(x0, y0, 0, 0)
        r = Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1)
        self.dirty.add(r)
        return r

    def take_dirty(self) -> list[Rect]:
        """The rectangles drawn into since the last call (for ``display.show(fb, dirty=...)``)."""
        return self.dirty.take()

    # -- fills ------------------------------------------------------------------------------------
    def fill_rect(self, x, y, w, h, color) -> Rect:
        """Fill columns x..x+w-1, rows y..y+h-1."""
        x, y, w, h = coord(x), coord(y), coord(w), coord(h)
        c = self._clip
        x0, y0 = max(x, c.x), max(y, c.y)
        x1, y1 = min(x + w, c.x + c.w), min(y + h, c.y + c.h)
        if x1 <= x0 or y1 <= y0:
            return Rect(x0, y0, 0, 0)
        self.fb[y0:y1, x0:x1] = as565(color)
        r = Rect(x0, y0, x1 - x0, y1 - y0)
        self.dirty.add(r)
        return r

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

    @staticmethod
    @lru_cache(maxsize=256)
    def _round_spans(h: int, r: int) -> np.ndarray:
        """Per row of an h-row rounded rectangle of corner radius r: the inset from each side (read-only)."""
        inset = np.zeros(h, np.int64)
        if r > 0:
            ext = raster.circle_extent(r)
            top = r - ext[r - np.arange(r)]          # rows 0..r-1: offsets r..1 from the corner centre
            inset[:r] = top
            inset[h - r:] = top[::-1]
        inset.flags.writeable = False
        return inset

    def fill_round_rect(self, x, y, w, h, radius, color) -> Rect:
        """A filled rectangle with corners rounded by midpoint quarter circles of ``radius``."""
        x, y, w, h = coord(x), coord(y), coord(w), coord(h)
        if w <= 0 or h <= 0:
            return Rect(x, y, 0, 0)
        r = max(0, min(coord(radius), (min(w, h) - 1) // 2))
        inset = self._round_spans(h, r)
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
        cl = self._cl()
        lines = text.split("\n") if "\n" in text else (text,)
        for n, line in enumerate(lines):
            glyphs, lw = f._run(line)
            lx = {"left": box.x, "center": box.x + (box.w - lw) // 2, "right": box.right - lw}[align]
            b = raster.draw_glyphs(self.fb, f.atlas, f.table, glyphs, lx, box.y + n * f.height, c, *cl)
            out = out.union(self._touch_bbox(b)) if out.w else self._touch_bbox(b)
        return out

    # -- polylines, polygons, curves -------------------------------------------------------------------
    def _fill(self, contours: list[np.ndarray], color, rule: str = "nonzero", aa: bool = False) -> Rect:
        if rule not in ("evenodd", "nonzero"):
            raise ValueError("fill rule must be 'evenodd' or 'nonzero', got %r" % (rule,))
        ex0, ey0, ex1, ey1 = geometry.edges(contours)
        if aa:
            b = raster.fill_polygon_aa(self.fb, ex0, ey0, ex1, ey1, rule == "nonzero", as565(color), AA_SUBROWS,
                                       *self._cl())
        else:
            b = raster.fill_polygon(self.fb, ex0, ey0, ex1, ey1, rule == "nonzero", as565(color), *self._cl())
        return self._touch_bbox(b)

    def fill_polygon(self, points, color, rule: str = "evenodd", aa: bool = False) -> Rect:
        """Fill a polygon ((N, 2) points) or several contours (a list of them: holes, glyphs) by the
        even-odd or nonzero winding rule; concave and self-intersecting shapes included. A pixel is in
        when its centre is (aa=True: blended by its area coverage)."""
        contours = [geometry.as_points(points)] if _is_point_list(points) else [geometry.as_points(c) for c in points]
        return self._fill(contours, color, rule, aa)

    def polyline(self, points, color, width: float = 1, join: str = "miter", cap: str = "butt",
                 closed: bool = False, aa: bool = False) -> Rect:
        """Connected line segments: width 1 without aa is Bresenham per segment; otherwise the stroke
        outline (joins miter/round/bevel, caps butt/square/round) filled by the nonzero rule."""
        p = geometry.as_points(points)
        if len(p) == 0:
            return Rect(0, 0, 0, 0)
        if width == 1 and not aa:
            q = np.floor(p + 0.5).astype(np.int64)     # pixel coordinates, halves up (as coord())
            if closed:
                q = np.concatenate([q, q[:1]])
            xs, ys = np.ascontiguousarray(q[:, 0]), np.ascontiguousarray(q[:, 1])
            return self._touch_bbox(raster.bresenham_polyline(self.fb, xs, ys, as565(color), *self._cl()))
        return self._fill(geometry.stroke(p, float(width), join, cap, closed), color, "nonzero", aa)

    def polygon(self, points, color, width: float = 1, join: str = "miter", aa: bool = False) -> Rect:
        """The closed outline of a polygon."""
        return self.polyline(points, color, width, join, "butt", True, aa)

    def aa_line(self, x0, y0, x1, y1, color, width: float = 1.0, cap: str = "butt") -> Rect:
        """A line ``width`` wide antialiased by the area each pixel has under it (end points may be fractional)."""
        return self.polyline([(x0, y0), (x1, y1)], color, width, "miter", cap, False, True)

    def ellipse(self, cx, cy, rx, ry, color) -> Rect:
        """The midpoint ellipse of semi-axes rx, ry, one pixel wide."""
        cx, cy, rx, ry = coord(cx), coord(cy), coord(rx), coord(ry)
        if rx < 0 or ry < 0:
            return Rect(cx, cy, 0, 0)
        qx, qy = raster.midpoint_ellipse_quadrant(rx, ry)
        xs = np.concatenate([cx + qx, cx - qx, cx - qx, cx + qx])
        ys = np.concatenate([cy + qy, cy + qy, cy - qy, cy - qy])
        return self._touch_bbox(raster.plot_points(self.fb, xs, ys, as565(color), *self._cl()))

    def fill_ellipse(self, cx, cy, rx, ry, color, aa: bool = False) -> Rect:
        """The filled ellipse: rows span the midpoint outline (aa=True: the true ellipse, area-sampled)."""
        if aa:
            return self._fill([geometry.ellipse_polygon(float(cx), float(cy), float(rx), float(ry))], color, aa=True)
        cx, cy, rx, ry = coord(cx), coord(cy), coord(rx), coord(ry)
        if rx < 0 or ry < 0:
            return Rect(cx, cy, 0, 0)
        ext = raster.ellipse_extent(rx, ry)
        half = np.concatenate([ext[::-1], ext[1:]])
        return self._touch_bbox(raster.fill_spans(self.fb, cy - ry, cx - half, cx + half, as565(color), *self._cl()))

    def arc(self, cx, cy, radius, start: float, end: float, color, width: float = 1, aa: bool = False,
            cap: str = "butt") -> Rect:
        """The arc of the circle from angle ``start`` to ``end`` (degrees, clockwise on screen from 3 o'clock,
        as Pillow's). Width 1 without aa: the midpoint circle's pixels in that angle range; otherwise a stroke."""
        a0, a1 = float(start), float(end)
        if not (math.isfinite(a0) and math.isfinite(a1)):
            raise ValueError("arc angles must be finite")
        if a1 < a0:
            a1 += 360.0 * math.ceil((a0 - a1) / 360.0)
        if width == 1 and not aa:
            cx, cy, r = coord(cx), coord(cy), coord(radius)
            if r < 0:
                return Rect(cx, cy, 0, 0)
            xs, ys = self._corner_points(cx, cy, cx, cy, r)
            ang = np.degrees(np.arctan2(ys - cy, xs - cx))
            rel = np.mod(ang - a0, 360.0)
            keep = (rel <= a1 - a0) | (a1 - a0 >= 360.0)
            return self._touch_bbox(raster.plot_points(self.fb, xs[keep], ys[keep], as565(color), *self._cl()))
        r, hw = float(radius), float(width) / 2
        if not (math.isfinite(r) and math.isfinite(hw) and abs(r) < COORD_LIMIT and hw > 0):
            raise ValueError("arc radius and width must be finite, width > 0")
        if cap not in ("butt", "round"):
            raise ValueError("arc cap must be 'butt' or 'round', got %r" % (cap,))
        cl = self._cl()
        b = raster.fill_sector(self.fb, float(cx), float(cy), r - hw, r + hw, math.radians(a0),
                               math.radians(a1 - a0), bool(aa), as565(color), *cl)
        out = self._touch_bbox(b)
        if cap == "round" and a1 - a0 < 360.0:
            for t in (math.radians(a0), math.radians(a1)):
                out = out.union(self.fill_ellipse(cx + r * math.cos(t), cy + r * math.sin(t), hw, hw, color, aa=True)
                                if aa else self.fill_circle(cx + r * math.cos(t), cy + r * math.sin(t), hw, color))
        return out

    def bezier(self, points, color, width: float = 1, aa: bool = False) -> Rect:
        """A quadratic (3 control points) or cubic (4) Bezier curve, flattened and stroked."""
        return self.polyline(geometry.bezier_points(geometry.as_points(points)), color, width, "round", "butt",
                             False, aa)

    def fill_path(self, path: geometry.Path, color, rule: str = "nonzero", aa: bool = False) -> Rect:
        """Fill every subpath of ``path`` (open ones closed) as one shape."""
        return self._fill([p for p, _ in path.polylines()], color, rule, aa)

    def stroke_path(self, path: geometry.Path, color, width: float = 1, join: str = "miter", cap: str = "butt",
                    aa: bool = False) -> Rect:
        out = Rect(0, 0, 0, 0)
        for p, closed in path.polylines():
            out = out.union(self.polyline(p, color, width, join, cap, closed, aa))
        return out

    def flood_fill(self, x, y, color, connectivity: int = 4) -> Rect:
        """Repaint the 4- or 8-connected region of (x, y)'s colour (within the clip) with ``color``."""
        if connectivity not in (4, 8):
            raise ValueError("connectivity must be 4 or 8, got %r" % (connectivity,))
        b = raster.flood_fill(self.fb, coord(x), coord(y), as565(color), connectivity == 8, *self._cl())
        return self._touch_bbox(b)

    # -- images ---------------------------------------------------------------------------------------
    def blit(self, src, x, y, key: int | None = None, alpha: int = 255) -> Rect:
        """Copy an (h, w) uint16 RGB565 image to (x, y): pixels equal to ``key`` skipped, the rest blended
        with constant ``alpha`` (255: copied)."""
        x, y = coord(x), coord(y)
        if key is None and alpha == 255:
            s = np.asarray(src)
            if s.ndim != 2 or s.dtype != np.uint16:
                raise ValueError("RGB565 image must be an (h, w) uint16 array, got %s %s" % (s.shape, s.dtype))
            r = Rect(x, y, s.shape[1], s.shape[0]).intersect(self._clip)
            if not r.empty:
                self.fb[r.y:r.bottom, r.x:r.right] = s[r.y - y:r.bottom - y, r.x - x:r.right - x]
            return self._touch(r)
        return self.sprite(Sprite.from_rgb565(src, key, alpha), x, y)

    def blit_rgba(self, rgba, x, y) -> Rect:
        """Blend an (h, w, 4) uint8 RGBA array or a Pillow image at (x, y) by its alpha."""
        return self.sprite(Sprite.from_rgba(rgba), x, y)

    def sprite(self, s: Sprite, x, y) -> Rect:
        """Draw a Sprite at (x, y): its alpha blends it over the frame (0 skips, 255 copies)."""
        b = raster.blend_image(self.fb, s.pixels, s.alpha, coord(x), coord(y), *self._cl())
        return self._touch_bbox(b)

    def to_image(self, zoom: int = 1):
        """The framebuffer as a Pillow RGB image (5/6-bit channels expanded by bit replication)."""
        return to_image(self.fb, zoom)


def _is_point_list(points) -> bool:
    """True for one polygon ((N, 2) numbers), False for a list of contours."""
    try:
        return np.asarray(points, dtype=np.float64).ndim == 2
    except ValueError:       # ragged: contours of different lengths
        return False
