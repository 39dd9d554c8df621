"""The canvas's pixel loops (numba): clipped spans, Bresenham lines, midpoint circle extents and
coverage blending in RGB565. Every kernel takes the clip as inclusive corners cx0, cy0, cx1, cy1
already inside the framebuffer, and writes no pixel outside it."""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def blend565(dst, color, a):
    """``color`` over ``dst`` with coverage a (0..255), per 5/6-bit channel, rounded to nearest."""
    if a >= 255:
        return color
    if a <= 0:
        return dst
    na = 255 - a
    r = (((color >> 11) & 0x1F) * a + ((dst >> 11) & 0x1F) * na + 127) // 255
    g = (((color >> 5) & 0x3F) * a + ((dst >> 5) & 0x3F) * na + 127) // 255
    b = ((color & 0x1F) * a + (dst & 0x1F) * na + 127) // 255
    return (r << 11) | (g << 5) | b


@njit(cache=True, inline="always")
def _span(fb, y, a, b, c, bx0, by0, bx1, by1):
    """Set row y's columns a..b to c; returns the bbox grown by them."""
    for x in range(a, b + 1):
        fb[y, x] = c
    return min(bx0, a), min(by0, y), max(bx1, b), max(by1, y)


@njit(cache=True, inline="always")
def _blend_pixel(fb, px, py, color, a, bx0, by0, bx1, by1):
    """Blend ``color`` at coverage a (0..255) into pixel (px, py); returns the bbox grown by it."""
    fb[py, px] = np.uint16(blend565(np.int64(fb[py, px]), color, a))
    return min(bx0, px), min(by0, py), max(bx1, px), max(by1, py)


@njit(cache=True)
def fill_spans(fb, y0, xl, xr, color, cx0, cy0, cx1, cy1):
    """Row y0 + i gets columns xl[i]..xr[i] (inclusive; empty if xr < xl). Returns the touched bbox
    (x0, y0, x1, y1), x0 > x1 when nothing was written."""
    bx0, by0, bx1, by1 = cx1 + 1, cy1 + 1, cx0 - 1, cy0 - 1
    c = np.uint16(color)
    for i in range(xl.shape[0]):
        y = y0 + i
        if y < cy0 or y > cy1:
            continue
        a = max(xl[i], cx0)
        b = min(xr[i], cx1)
        if a > b:
            continue
        bx0, by0, bx1, by1 = _span(fb, y, a, b, c, bx0, by0, bx1, by1)
    return bx0, by0, bx1, by1


@njit(cache=True)
def plot_points(fb, xs, ys, color, cx0, cy0, cx1, cy1):
    """Set the listed pixels that fall inside the clip; returns the touched bbox."""
    bx0, by0, bx1, by1 = cx1 + 1, cy1 + 1, cx0 - 1, cy0 - 1
    c = np.uint16(color)
    for i in range(xs.shape[0]):
        x, y = xs[i], ys[i]
        if cx0 <= x <= cx1 and cy0 <= y <= cy1:
            bx0, by0, bx1, by1 = _span(fb, y, x, x, c, bx0, by0, bx1, by1)
    return bx0, by0, bx1, by1


@njit(cache=True)
def bresenham_line(fb, x0, y0, x1, y1, color, cx0, cy0, cx1, cy1):
    """Bresenham's line from (x0, y0) to (x1, y1), both ends drawn, any octant.

    Step k of the major axis puts the minor coordinate at round(k * minor / major) with halves
    rounded away from the start: exactly what the incremental decision variable produces
    (tinygl.algorithms.bresenham), written in closed form so that only the steps that can fall
    inside the clip are visited (a line a million pixels long off-screen costs nothing).
    """
    dx, dy = x1 - x0, y1 - y0
    sx = 1 if dx >= 0 else -1
    sy = 1 if dy >= 0 else -1
    adx, ady = abs(dx), abs(dy)
    xmajor = adx >= ady
    n = adx if xmajor else ady          # steps; n + 1 pixels
    m = ady if xmajor else adx
    # the steps where the major coordinate is inside the clip
    if xmajor:
        lo_c, hi_c, start, s = cx0, cx1, x0, sx
        lo_o, hi_o, ostart, so = cy0, cy1, y0, sy
    else:
        lo_c, hi_c, start, s = cy0, cy1, y0, sy
        lo_o, hi_o, ostart, so = cx0, cx1, x0, sx
    if s > 0:
        k0, k1 = lo_c - start, hi_c - start
    else:
        k0, k1 = start - hi_c, start - lo_c
    k0, k1 = max(k0, 0), min(k1, n)
    # and where the minor coordinate is (a superset from floating point, checked per pixel below)
    if m > 0:
        if so > 0:
            o0, o1 = lo_o - ostart, hi_o - ostart
        else:
            o0, o1 = ostart - hi_o, ostart - lo_o
        ratio = n / m
        k0 = max(k0, int(np.floor((o0 - 0.5) * ratio)) - 2)
        k1 = min(k1, int(np.ceil((o1 + 0.5) * ratio)) + 2)
    elif not lo_o <= ostart <= hi_o:
        k1 = -1
    bx0, by0, bx1, by1 = cx1 + 1, cy1 + 1, cx0 - 1, cy0 - 1
    c = np.uint16(color)
    two_n = 2 * n
    for k in range(k0, k1 + 1):
        off = (2 * k * m + n) // two_n if n > 0 else 0
        if xmajor:
            x, y = x0 + sx * k, y0 + sy * off
        else:
            x, y = x0 + sx * off, y0 + sy * k
        if cx0 <= x <= cx1 and cy0 <= y <= cy1:
            bx0, by0, bx1, by1 = _span(fb, y, x, x, c, bx0, by0, bx1, by1)
    return bx0, by0, bx1, by1


@njit(cache=True)
def midpoint_circle_octant(r):
    """The midpoint circle algorithm's second-octant points (x, y), x from 0 up to y, of radius r:
    (2, n) int64. The other seven octants are their reflections."""
    n = int(r / np.sqrt(2.0)) + 2
    out = np.empty((2, n), np.int64)
    x, y, d, k = 0, r, 1 - r, 0
    while x <= y:
        out[0, k], out[1, k] = x, y
        k += 1
        if d < 0:
            d += 2 * x + 3
        else:
            d += 2 * (x - y) + 5
            y -= 1
        x += 1
    return out[:, :k]


@njit(cache=True)
def circle_extent(r):
    """ext[dy] for dy = 0..r: the half-width of the midpoint circle of radius r at row offset dy
    (its rightmost outline pixel), so a filled circle's rows hold exactly its outline's span."""
    pts = midpoint_circle_octant(r)
    ext = np.zeros(r + 1, np.int64)
    for i in range(pts.shape[1]):
        x, y = pts[0, i], pts[1, i]
        ext[y] = max(ext[y], x)
        ext[x] = max(ext[x], y)
    return ext


@njit(cache=True)
def draw_glyphs(fb, atlas, table, glyphs, x, y, color, cx0, cy0, cx1, cy1):
    """One line of text: glyph numbers ``glyphs`` of a font strip, pen starting at column x, line top
    at row y, blended in ``color``; returns the bbox of the pixels written."""
    h = atlas.shape[0]
    bx0, by0, bx1, by1 = cx1 + 1, cy1 + 1, cx0 - 1, cy0 - 1
    pen = x
    c = np.int64(color)
    for g in glyphs:
        sx, w, bearing, advance = table[g, 0], table[g, 1], table[g, 2], table[g, 3]
        gx = pen + bearing
        for j in range(max(0, cy0 - y), min(h, cy1 - y + 1)):
            py = y + j
            for i in range(max(0, cx0 - gx), min(w, cx1 - gx + 1)):
                a = np.int64(atlas[j, sx + i])
                if a == 0:
                    continue
                bx0, by0, bx1, by1 = _blend_pixel(fb, gx + i, py, c, a, bx0, by0, bx1, by1)
        pen += advance
    return bx0, by0, bx1, by1


@njit(cache=True)
def midpoint_ellipse_quadrant(rx, ry):
    """The midpoint ellipse algorithm's first-quadrant points (x, y) of semi-axes rx, ry, from (0, ry)
    round to (rx, 0): region 1 steps x while the slope is above -1, region 2 steps y. (2, n) int64."""
    out = np.empty((2, 2 * (rx + ry) + 2), np.int64)
    k = 0
    rx2, ry2 = rx * rx, ry * ry
    x, y = 0, ry
    px, py = 0, 2 * rx2 * y
    # region 1: decision at the midpoint (x + 1, y - 1/2), times 4 to stay in integers
    d = 4 * ry2 - 4 * rx2 * ry + rx2
    while px < py:
        out[0, k], out[1, k] = x, y
        k += 1
        x += 1
        px += 2 * ry2
        if d < 0:
            d += 4 * ry2 + 2 * 2 * px
        else:
            y -= 1
            py -= 2 * rx2
            d += 4 * ry2 + 2 * 2 * px - 2 * 2 * py
    # region 2: decision at (x + 1/2, y - 1), times 4
    d = ry2 * (2 * x + 1) * (2 * x + 1) + 4 * rx2 * (y - 1) * (y - 1) - 4 * rx2 * ry2
    while y >= 0:
        out[0, k], out[1, k] = x, y
        k += 1
        y -= 1
        py -= 2 * rx2
        if d > 0:
            d += 4 * rx2 - 2 * py
        else:
            x += 1
            px += 2 * ry2
            d += 4 * rx2 - 2 * py + 2 * px
    return out[:, :k]


@njit(cache=True)
def ellipse_extent(rx, ry):
    """ext[dy], dy = 0..ry: the midpoint ellipse's half-width at row offset dy (rightmost outline pixel)."""
    pts = midpoint_ellipse_quadrant(rx, ry)
    ext = np.zeros(ry + 1, np.int64)
    for i in range(pts.shape[1]):
        x, y = pts[0, i], pts[1, i]
        if 0 <= y <= ry:
            ext[y] = max(ext[y], x)
    return ext


@njit(cache=True)
def _crossings(ex0, ey0, ex1, ey1, ys, xs, ws):
    """Edges crossing the horizontal line at ys (half-open in y), sorted by x: count, xs, winding."""
    n = 0
    for e in range(ex0.shape[0]):
        a, b = ey0[e], ey1[e]
        if (a <= ys < b) or (b <= ys < a):
            xs[n] = ex0[e] + (ys - a) / (b - a) * (ex1[e] - ex0[e])
            ws[n] = 1 if b > a else -1
            n += 1
    for i in range(1, n):          # insertion sort: a scan line crosses few edges
        xv, wv = xs[i], ws[i]
        j = i - 1
        while j >= 0 and xs[j] > xv:
            xs[j + 1], ws[j + 1] = xs[j], ws[j]
            j -= 1
        xs[j + 1], ws[j + 1] = xv, wv
    return n


@njit(cache=True)
def _inside_spans(ex0, ey0, ex1, ey1, ys, nonzero, xs, ws, spans):
    """The inside intervals [l, r) of the horizontal line at ys by the even-odd or nonzero rule, put in
    spans[:k]; returns k."""
    n = _crossings(ex0, ey0, ex1, ey1, ys, xs, ws)
    k = 0
    wind = 0
    for i in range(n - 1):
        wind += ws[i]
        if (wind != 0) if nonzero else (i % 2) == 0:
            spans[k, 0], spans[k, 1] = xs[i], xs[i + 1]
            k += 1
    return k


@njit(cache=True)
def fill_polygon(fb, ex0, ey0, ex1, ey1, nonzero, color, cx0, cy0, cx1, cy1):
    """Scan-line fill of closed contours given as edges (x0, y0) -> (x1, y1), vertices on pixel centres:
    pixel (px, py) is filled when its centre is inside by the even-odd or nonzero winding rule, edges
    half-open (a centre exactly on a left or top edge is in, on a right or bottom edge out)."""
    bx0, by0, bx1, by1 = cx1 + 1, cy1 + 1, cx0 - 1, cy0 - 1
    if ex0.shape[0] == 0:
        return bx0, by0, bx1, by1
    y_lo = max(cy0, int(np.ceil(min(ey0.min(), ey1.min()))))
    y_hi = min(cy1, int(np.ceil(max(ey0.max(), ey1.max()))) - 1)
    xs = np.empty(ex0.shape[0], np.float64)
    ws = np.empty(ex0.shape[0], np.int64)
    spans = np.empty((ex0.shape[0], 2), np.float64)
    c = np.uint16(color)
    for y in range(y_lo, y_hi + 1):
        for k in range(_inside_spans(ex0, ey0, ex1, ey1, np.float64(y), nonzero, xs, ws, spans)):
            a = max(int(np.ceil(spans[k, 0])), cx0)
            b = min(int(np.ceil(spans[k, 1])) - 1, cx1)
            if a <= b:
                bx0, by0, bx1, by1 = _span(fb, y, a, b, c, bx0, by0, bx1, by1)
    return bx0, by0, bx1, by1


@njit(cache=True)
def fill_polygon_aa(fb, ex0, ey0, ex1, ey1, nonzero, color, sub, cx0, cy0, cx1, cy1):
    """The same shapes antialiased by area coverage: ``sub`` sample rows per pixel row, each
    span's horizontal coverage of a pixel exact; the summed coverage blends ``color`` in."""
    bx0, by0, bx1, by1 = cx1 + 1, cy1 + 1, cx0 - 1, cy0 - 1
    if ex0.shape[0] == 0 or cx0 > cx1:
        return bx0, by0, bx1, by1
    y_lo = max(cy0, int(np.floor(min(ey0.min(), ey1.min()) + 0.5)))
    y_hi = min(cy1, int(np.ceil(max(ey0.max(), ey1.max()) - 0.5)))
    x_min = min(ex0.min(), ex1.min())
    x_max = max(ex0.max(), ex1.max())
    xlo = max(cx0, int(np.floor(x_min + 0.5)))
    xhi = min(cx1, int(np.ceil(x_max - 0.5)))
    if xlo > xhi:
        return bx0, by0, bx1, by1
    xs = np.empty(ex0.shape[0], np.float64)
    ws = np.empty(ex0.shape[0], np.int64)
    spans = np.empty((ex0.shape[0], 2), np.float64)
    acc = np.zeros(xhi - xlo + 1, np.float64)
    c = np.int64(color)
    for y in range(y_lo, y_hi + 1):
        acc[:] = 0.0
        for s in range(sub):
            ys = y - 0.5 + (s + 0.5) / sub
            for k in range(_inside_spans(ex0, ey0, ex1, ey1, ys, nonzero, xs, ws, spans)):
                # continuous span [l, r); pixel px covers [px - 0.5, px + 0.5)
                l = max(spans[k, 0], xlo - 0.5)
                r = min(spans[k, 1], xhi + 0.5)
                if l >= r:
                    continue
                pl = int(np.floor(l + 0.5))
                pr = int(np.floor(r + 0.5))
                if pl == pr:
                    acc[pl - xlo] += r - l
                else:
                    acc[pl - xlo] += pl + 0.5 - l
                    for px in range(pl + 1, min(pr, xhi + 1)):
                        acc[px - xlo] += 1.0
                    if pr <= xhi:
                        acc[pr - xlo] += r - (pr - 0.5)
        for i in range(acc.shape[0]):
            a = np.int64(acc[i] / sub * 255.0 + 0.5)
            if a <= 0:
                continue
            bx0, by0, bx1, by1 = _blend_pixel(fb, xlo + i, y, c, min(a, 255), bx0, by0, bx1, by1)
    return bx0, by0, bx1, by1


@njit(cache=True)
def blend_image(fb, src, alpha, x, y, cx0, cy0, cx1, cy1):
    """Blend an (h, w) RGB565 image with (h, w) uint8 alpha onto fb at (x, y); returns the touched bbox."""
    h, w = src.shape
    bx0, by0, bx1, by1 = cx1 + 1, cy1 + 1, cx0 - 1, cy0 - 1
    for j in range(max(0, cy0 - y), min(h, cy1 - y + 1)):
        for i in range(max(0, cx0 - x), min(w, cx1 - x + 1)):
            a = np.int64(alpha[j, i])
            if a == 0:
                continue
            bx0, by0, bx1, by1 = _blend_pixel(fb, x + i, y + j, np.int64(src[j, i]), a, bx0, by0, bx1, by1)
    return bx0, by0, bx1, by1


@njit(cache=True)
def flood_fill(fb, x, y, color, eight, cx0, cy0, cx1, cy1):
    """Replace the 4- or 8-connected region of (x, y)'s colour, inside the clip, by ``color``:
    an explicit stack of seed pixels, each row run filled at once (no recursion)."""
    bx0, by0, bx1, by1 = cx1 + 1, cy1 + 1, cx0 - 1, cy0 - 1
    if not (cx0 <= x <= cx1 and cy0 <= y <= cy1):
        return bx0, by0, bx1, by1
    old = fb[y, x]
    c = np.uint16(color)
    if old == c:
        return bx0, by0, bx1, by1
    # a pixel is pushed at most by the filled runs beside it in the rows above and below (<= 6)
    stack = np.empty((2, 6 * (cx1 - cx0 + 1) * (cy1 - cy0 + 1) + 8), np.int64)
    stack[0, 0], stack[1, 0] = x, y
    top = 1
    reach = 1 if eight else 0
    while top > 0:
        top -= 1
        sx, sy = stack[0, top], stack[1, top]
        if fb[sy, sx] != old:
            continue
        l = sx
        while l > cx0 and fb[sy, l - 1] == old:
            l -= 1
        r = sx
        while r < cx1 and fb[sy, r + 1] == old:
            r += 1
        bx0, by0, bx1, by1 = _span(fb, sy, l, r, c, bx0, by0, bx1, by1)
        for ny in (sy - 1, sy + 1):
            if ny < cy0 or ny > cy1:
                continue
            i = max(cx0, l - reach)
            end = min(cx1, r + reach)
            while i <= end:
                if fb[ny, i] == old and (i == end or fb[ny, i + 1] != old):
                    stack[0, top], stack[1, top] = i, ny     # one seed per run of the old colour
                    top += 1
                i += 1
    return bx0, by0, bx1, by1


@njit(cache=True)
def bresenham_polyline(fb, xs, ys, color, cx0, cy0, cx1, cy1):
    """Bresenham segments between consecutive points (one call for a whole plot line)."""
    bx0, by0, bx1, by1 = cx1 + 1, cy1 + 1, cx0 - 1, cy0 - 1
    for i in range(max(1, xs.shape[0] - 1)):
        j = min(i + 1, xs.shape[0] - 1)
        a0, a1, a2, a3 = bresenham_line(fb, xs[i], ys[i], xs[j], ys[j], color, cx0, cy0, cx1, cy1)
        bx0, by0, bx1, by1 = min(bx0, a0), min(by0, a1), max(bx1, a2), max(by1, a3)
    return bx0, by0, bx1, by1


@njit(cache=True)
def _edge_cover(dist):
    """Coverage of a pixel whose centre is ``dist`` pixels inside a straight edge (negative: outside)."""
    return min(1.0, max(0.0, dist + 0.5))


@njit(cache=True)
def _sector_pixel(fb, px, py, cx, cy, r_in, r_out, a0, sweep, u, aa, c, bx0, by0, bx1, by1):
    """One pixel of fill_sector: its coverage, blended in; returns the grown bbox. ``u`` holds the
    unit vectors of the start and end angles (x0, y0, x1, y1)."""
    two_pi = 2 * np.pi
    dx, dy = px - cx, py - cy
    d = np.sqrt(dx * dx + dy * dy)
    radial = min(d - r_in, r_out - d) if r_in > 0 else r_out - d
    if radial < -0.5 or (not aa and (radial < 0 or d >= r_out)):   # the outer circle half-open
        return bx0, by0, bx1, by1
    if not aa:                # the wedge by two cross products, no angle needed
        if sweep >= two_pi:
            return _blend_pixel(fb, px, py, c, 255, bx0, by0, bx1, by1)
        u0x, u0y, u1x, u1y = u
        if sweep <= np.pi:
            inside = u0x * dy - u0y * dx >= 0 and dx * u1y - dy * u1x >= 0
        else:                 # the complement of the (narrower) wedge from the end back to the start
            inside = not (u1x * dy - u1y * dx > 0 and dx * u0y - dy * u0x > 0)
        if not inside:
            return bx0, by0, bx1, by1
        return _blend_pixel(fb, px, py, c, 255, bx0, by0, bx1, by1)
    cover = _edge_cover(radial)
    if sweep < two_pi:
        rel = (np.arctan2(dy, dx) - a0) % two_pi
        if rel <= sweep:      # inside: distance to the nearer radial edge
            edge = min(rel, sweep - rel)
            side = d * np.sin(edge) if edge < np.pi / 2 else d
        else:                 # outside: distance to the nearer edge, negative
            edge = min(rel - sweep, two_pi - rel)
            side = -(d * np.sin(edge) if edge < np.pi / 2 else d)
        cover *= _edge_cover(side)
    a = np.int64(cover * 255.0 + 0.5)
    if a <= 0:
        return bx0, by0, bx1, by1
    return _blend_pixel(fb, px, py, c, a, bx0, by0, bx1, by1)


@njit(cache=True)
def fill_sector(fb, cx, cy, r_in, r_out, a0, sweep, aa, color, cx0, cy0, cx1, cy1):
    """The ring r_in <= |p - c| < r_out between angles a0 and a0 + sweep (radians, clockwise on
    screen from 3 o'clock), each pixel sampled at its centre; with ``aa`` blended by the coverage
    of the nearest radial and angular boundary (exact for straight edges, close for arcs). Each row
    visits only the columns of the ring (its one or two runs), padded by a pixel."""
    bx0, by0, bx1, by1 = cx1 + 1, cy1 + 1, cx0 - 1, cy0 - 1
    c = np.int64(color)
    pad = 0.5 if aa else 0.0
    ro, ri = r_out + pad, r_in - pad
    u = (np.cos(a0), np.sin(a0), np.cos(a0 + sweep), np.sin(a0 + sweep))
    for py in range(max(cy0, int(np.floor(cy - ro)) - 1), min(cy1, int(np.ceil(cy + ro)) + 1) + 1):
        dy2 = (py - cy) * (py - cy)
        if dy2 > ro * ro:
            continue
        xo = np.sqrt(ro * ro - dy2)
        xi = np.sqrt(ri * ri - dy2) if ri > 0 and dy2 < ri * ri else -1.0
        lo, hi = int(np.floor(cx - xo)) - 1, int(np.ceil(cx + xo)) + 1
        if xi > 3.0:          # two runs, left and right of the hole (apart by more than their padding)
            runs = ((lo, int(np.ceil(cx - xi)) + 1), (int(np.floor(cx + xi)) - 1, hi))
        else:
            runs = ((lo, hi), (0, -1))
        for a, b in runs:
            for px in range(max(cx0, a), min(cx1, b) + 1):
                bx0, by0, bx1, by1 = _sector_pixel(fb, px, py, cx, cy, r_in, r_out, a0, sweep, u, aa, c,
                                                   bx0, by0, bx1, by1)
    return bx0, by0, bx1, by1
