"""Delta encoder: the host's copy of the panel, changed pixels -> rectangles -> RECT payloads.

Per frame (compiled with numba): the changed pixels against the copy, covered by tight
rectangles (tinygl/link/tiles.py), each SOLID or cut into bands of whole rows that fit the
device's max_payload (tinygl/link/bands.py). A 16-row block weighs its rectangles and
encodings one frame in REPRICE_EVERY (blocks take turns) or when it has no record of them:
every split of its rows priced in one pass (tinygl/link/prices.py), each band encoded once with
the encoding its price makes cheapest, else RAW. The other frames it keeps last frame's split
and tries RLE and the encodings its bands had last frame for real on each band. With a
byte budget, bands are sent oldest-change first and the rest deferred to the next frame (the
copy only takes what was sent), so the link never builds a backlog and every change lands
within a bounded number of frames. FRAME_END's CRC comes from cached row CRCs (tinygl/link/crc.py).
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from tinygl.firmware import tglwire
from tinygl.link import bands, prices, tiles
from tinygl.link.crc import FrameCRC

# a block weighs every split of its rows and every encoding, pricing them, once in this many frames
# (blocks take turns) or when it has no record of them (tiles.find_rects, prices.block_encodings);
# the other frames it keeps last frame's split and tries RLE and last frame's encodings for real
# (8 rather than 4: bytes within 1 % on the bench animations, the search about half as long)
REPRICE_EVERY = 8
ALL_ENCODINGS = (tglwire.ENCMASK_RAW | tglwire.ENCMASK_RLE | tglwire.ENCMASK_SOLID | tglwire.ENCMASK_DELTA
                 | tglwire.ENCMASK_TDELTA | tglwire.ENCMASK_HDELTA)


@dataclass(frozen=True)
class Band:
    """One RECT packet's content: a rectangle, its encoding and encoded pixel data."""
    x: int
    y: int
    w: int
    h: int
    encoding: int
    data: bytes

    def payload(self) -> bytes:
        return tglwire.pack_rect_header(self.x, self.y, self.w, self.h, self.encoding) + self.data


@dataclass
class EncodedFrame:
    """What one call of Encoder.encode produced: bands to send (in order) and the frame CRC.

    The bands live in one byte buffer plus a table (x, y, w, h, encoding, offset, length per
    band); ``bands`` builds the Band objects when asked, so encoding stays in compiled code.
    ``version`` 2 sends them packed into RECTS packets of at most ``max_payload`` bytes.
    """
    table: np.ndarray             # (B, 7) int64
    data: bytes
    crc: int = 0                  # crc32 of the host copy after these bands, big-endian RGB565
    full: bool = False            # the copy was invalid: a full refresh
    deferred: int = 0             # bands held back by the byte budget
    encode_ms: float = 0.0
    version: int = 1
    max_payload: int = tglwire.DEFAULT_MAX_PAYLOAD

    @cached_property
    def bands(self) -> list[Band]:
        d = self.data
        return [Band(x, y, w, h, enc, d[off:off + n]) for x, y, w, h, enc, off, n in self.table.tolist()]

    def payloads(self) -> list[bytes]:
        """The RECT payload of every band, in order."""
        return packed_payloads(self.table, self.data, 0, tglwire.RECT_HEADER_SIZE)

    @cached_property
    def packets(self) -> list[tuple[int, bytes]]:
        """(packet type, payload) to send, in order: a RECT per band (v1) or RECTS packets (v2)."""
        if self.version < 2:
            return [(tglwire.RECT, p) for p in self.payloads()]
        return [(tglwire.RECTS, p) for p in packed_payloads(self.table, self.data, self.max_payload,
                                                            tglwire.RECTS_ENTRY_SIZE)]

    @property
    def wire_bytes(self) -> int:
        """Bytes on the wire of all rectangle packets (framing included)."""
        if self.version >= 2:
            return sum(len(p) + tglwire.OVERHEAD for _, p in self.packets)
        n = len(self.table)
        return int(self.table[:, 6].sum()) + n * (tglwire.OVERHEAD + tglwire.RECT_HEADER_SIZE)


def packed_payloads(table: np.ndarray, data: bytes, max_payload: int, entry_size: int) -> list[bytes]:
    """Bands (a table as EncodedFrame's) as payloads, in order: with ``entry_size`` RECTS_ENTRY_SIZE
    packed into RECTS payloads of <= max_payload bytes, with RECT_HEADER_SIZE one RECT payload each."""
    if not len(table):
        return []
    out, ends, n = bands.pack_entries(table, np.frombuffer(data, np.uint8), max_payload, entry_size)
    buf = out.tobytes()
    starts = [0] + ends[:n - 1].tolist()
    return [buf[a:b] for a, b in zip(starts, ends[:n].tolist())]


def as_frame(fb, width: int, height: int) -> np.ndarray:
    """Validate a frame (an (H, W) uint16 RGB565 array, an object with .color, or a Pillow image) for this panel."""
    arr = getattr(fb, "color", fb)
    if hasattr(arr, "getbands"):  # a Pillow image: its RGB565 frame (tinygl.color.from_image)
        from tinygl.color import from_image
        arr = from_image(arr)
    if not isinstance(arr, np.ndarray):
        raise TypeError("frame must be a numpy array of RGB565 uint16, got %s" % type(arr).__name__)
    if arr.dtype != np.uint16:
        raise TypeError("frame dtype must be uint16 (RGB565), got %s" % arr.dtype)
    if arr.shape != (height, width):
        raise ValueError("frame shape %s does not match the panel's %dx%d (expected (%d, %d))"
                         % (arr.shape, width, height, height, width))
    return arr


def dirty_slices(dirty, width: int, height: int) -> list[tuple[slice, slice]]:
    """The (x, y, w, h) rectangles of a dirty hint as (rows, columns) slices clipped to the frame."""
    out = []
    for rect in dirty:
        try:
            x, y, w, h = (int(v) for v in rect)
        except (TypeError, ValueError):
            raise TypeError("dirty rectangles must be (x, y, w, h) ints, got %r" % (rect,)) from None
        out.append((slice(min(max(0, y), height), min(max(0, y + h), height)),
                    slice(min(max(0, x), width), min(max(0, x + w), width))))
    return out


class Encoder:
    """Keeps the image the panel shows and turns each new frame into RECT bands.

    ``tile`` (width, height) is the granularity at which the byte budget tracks how long a
    change has been waiting. ``packet_cost`` is what one more RECT packet is worth in bytes when
    choosing rectangles: its framing by default; more on links limited by round trips rather
    than bandwidth (LinkDisplay sets it from the measured link).
    """

    def __init__(self, width: int, height: int, max_payload: int = tglwire.DEFAULT_MAX_PAYLOAD,
                 encodings: int = ALL_ENCODINGS, tile: tuple[int, int] = (16, 8), version: int = 1) -> None:
        self.width, self.height = int(width), int(height)
        self.version = version
        # bytes a band costs besides its data: its own packet (v1) or its entry in a RECTS (v2)
        self.header = tglwire.RECTS_ENTRY_SIZE if version >= 2 else tglwire.RECT_HEADER_SIZE
        self.band_cost = self.header + (1 if version >= 2 else tglwire.OVERHEAD)
        self.set_max_payload(max_payload)
        self.use_rle = bool(encodings & tglwire.ENCMASK_RLE)
        self.use_solid = bool(encodings & tglwire.ENCMASK_SOLID)
        self.use_hdelta = bool(encodings & tglwire.ENCMASK_HDELTA)
        # DELTA only without HDELTA: with it, pricing DELTA as well changed no bench animation's
        # bytes by more than 0.4 % (HDELTA, RLE or TDELTA was as small) and cost about a fifth
        # of the pricing pass
        self.use_delta = bool(encodings & tglwire.ENCMASK_DELTA) and not self.use_hdelta
        # TDELTA codes over the device's shadow frame: v2 sessions with a device announcing it
        self.use_tdelta = bool(encodings & tglwire.ENCMASK_TDELTA) and version >= 2
        self.tile_w, self.tile_h = tile
        self.packet_cost = self.band_cost
        self.shadow = np.zeros((self.height, self.width), np.uint16)
        self._crc = FrameCRC(self.height, self.width)
        self._changes = np.empty((self.height, self.width), bool)
        blocks = -(-self.height // tiles.BLOCK)
        self._split_hint = np.full(blocks, -1, np.int64)   # each block's last split (-1: none)
        self._won = np.zeros(blocks, np.int64)          # each block's encodings last frame (price planes' bits)
        self._block_use = np.empty((blocks, 4), bool)
        self._weighed = np.ones(blocks, bool)           # the blocks whose rectangles were priced this frame
        self._settled = np.zeros(blocks, np.int64)      # weighs in a row that kept each block's split
        self._frames = 0
        self.stale = np.ones((self.height, self.width), bool)  # panel content unknown here
        self.age = np.zeros((-(-self.height // self.tile_h), -(-self.width // self.tile_w)), np.int64)
        self._out = np.empty(3 * self.width * self.height + bands.OUT_SLACK, np.uint8)
        self._tab = np.empty((self.width * self.height + 1, 7), np.int64)
        self._rect_work = tiles.rect_work(self.height, self.width)
        self._band_work = bands.band_work(self.height, self.width, self._out.shape[0])
        self.prices = prices.Prices(self.height, self.width)

    def set_max_payload(self, max_payload: int) -> None:
        """Bands of later encode() / split() calls fit ``max_payload`` bytes (loss adaptation)."""
        if max_payload < self.header + 2:
            raise ValueError("max_payload %d too small for one pixel" % max_payload)
        self.max_payload = max_payload
        self.room = max_payload - self.header   # pixel data bytes per band

    def split(self, frame: np.ndarray, ptype: int, payload: bytes, max_payload: int) -> list[bytes]:
        """A RECT or RECTS payload of ``frame`` cut into payloads of the same type of at most
        ``max_payload`` bytes.

        Every band encode() makes holds frame[y:y+h, x:x+w], so the pieces are re-encoded from
        the frame (any encoding) rather than decoded, never as TDELTA: the device may already
        have drawn the original, and a piece must mean the same drawn once or twice.
        """
        header = tglwire.RECTS_ENTRY_SIZE if ptype == tglwire.RECTS else tglwire.RECT_HEADER_SIZE
        if max_payload < header + 2:
            raise ValueError("max_payload %d too small for one pixel" % max_payload)
        if ptype == tglwire.RECTS:
            boxes = [e[:4] for e in tglwire.rects_entries(payload)]
        else:
            boxes = [tglwire.unpack_rect_header(payload)[:4]]
        rects = np.array([[x, y, x + w - 1, y + h - 1] for x, y, w, h in boxes], np.int32).reshape(-1, 4)
        nb, used = bands.encode_rects(np.ascontiguousarray(frame), rects, max_payload - header,
                                      self.use_rle, self.use_solid, self._out, self._tab, self.use_delta,
                                      self.shadow, False, self.use_hdelta)
        table, data = self._tab[:nb].copy(), self._out[:used].tobytes()
        if ptype == tglwire.RECTS:
            return packed_payloads(table, data, max_payload, tglwire.RECTS_ENTRY_SIZE)
        return EncodedFrame(table, data).payloads()

    def invalidate(self) -> None:
        """Forget what the panel shows (reset, reconnect, CRC mismatch): next frame is a full refresh."""
        self.stale[:] = True

    def _tile_ages(self, frame: np.ndarray) -> np.ndarray:
        """(ny, nx) bool: tiles still holding pixels the panel does not show yet."""
        d = self._changed(frame, None)
        t = np.logical_or.reduceat(d, np.arange(0, self.height, self.tile_h), axis=0)
        return np.logical_or.reduceat(t, np.arange(0, self.width, self.tile_w), axis=1)

    def encode(self, fb, budget: int | None = None, dirty=None) -> EncodedFrame:
        """Encode the changes from the panel copy to ``fb``; update the copy with what is sent.

        ``budget``: max wire bytes of RECT packets for this frame (at least one band is always
        sent); None = unlimited. ``dirty``: (x, y, w, h) rectangles holding every change the caller
        made (tinygl.draw2d's dirty region): only they are compared and sent; changes outside wait
        for a frame without a hint. A full refresh ignores the hint.
        """
        t0 = time.perf_counter()
        frame = np.ascontiguousarray(as_frame(fb, self.width, self.height))
        any_stale = bool(self.stale.any())
        full = any_stale and bool(self.stale.all())
        # TDELTA only where the copy is known everywhere (what the device's shadow holds)
        tdelta = self.use_tdelta and not any_stale
        prev = self.shadow if tdelta else bands.NO_PREV
        changed = self._changed(frame, None if full else dirty)
        use = np.array([self.use_rle, self.use_delta, tdelta, self.use_hdelta])
        p = self.prices
        p.prepare(frame, prev, changed, use, tiles.BLOCK, extents=False)
        block_use = self._block_use
        if full:
            rects = np.array([[0, 0, self.width - 1, self.height - 1]], np.int32)
            block_use[:] = use
            self._weighed[:] = True
            p.price_all(frame, prev, changed, use, tiles.BLOCK)
        else:   # prices the rectangles it weighs: one pass over their pixels for every encoding
            prices.block_encodings(use, self._won, self._frames, REPRICE_EVERY, block_use)
            rects = tiles.find_rects(changed, frame, self.room, tiles.GAP, int(self.packet_cost), block_use, prev,
                                     (p.planes, p.lengths, p.meta, p.tables, p.hist, p.thist),
                                     p.first, p.last, self._split_hint, self._won, self._frames, REPRICE_EVERY,
                                     self._weighed, self._settled, self._rect_work)
        self._frames += 1
        nb, used = bands.encode_priced(frame, rects, self.room, self.use_solid, self._out, self._tab, prev,
                                       block_use, self.height if full else tiles.BLOCK,
                                       p.planes, p.lengths, p.meta, p.scale, p.calib, self._won, self._weighed,
                                       self._band_work)
        table = self._tab[:nb].copy()
        if budget is not None and nb:
            table = table[self._within_budget(table.tolist(), budget)]
        deferred = nb - len(table)
        if deferred or (dirty is not None and not full):   # the copy takes only the bands sent
            for x, y, w, h in table[:, :4].tolist():
                self.shadow[y:y + h, x:x + w] = frame[y:y + h, x:x + w]
                self.stale[y:y + h, x:x + w] = False
                self._crc.dirty[y:y + h] = True
            if deferred:
                self.age = np.where(self._tile_ages(frame), self.age + 1, 0)
        else:   # every change sent: the copy takes the changed pixels of each row
            tiles.commit(self.shadow, frame, p.first, p.last, self._crc.dirty)
            if any_stale:
                self.stale[:] = False
            self.age[:] = 0
        crc = self._crc.crc(self.shadow)
        return EncodedFrame(table, self._out[:used].tobytes(), crc, full, deferred,
                            (time.perf_counter() - t0) * 1e3, self.version, self.max_payload)

    def _changed(self, frame: np.ndarray, dirty) -> np.ndarray:
        """(H, W) bool: the pixels to send, compared only inside the dirty hint's rectangles if
        given; the prices' first and last hold each row's first and last of them."""
        p = self.prices
        if dirty is None:
            tiles.changed_mask(self.shadow, frame, self.stale, self._changes, p.first, p.last)
            return self._changes
        changed = np.zeros((self.height, self.width), bool)
        for rows, cols in dirty_slices(dirty, self.width, self.height):
            changed[rows, cols] = (self.shadow[rows, cols] != frame[rows, cols]) | self.stale[rows, cols]
        prices.row_extents(changed, p.first, p.last)
        return changed

    def _within_budget(self, tab: list, budget: int) -> list[int]:
        """Indices of the bands to send now: oldest pending change first, then screen order."""
        th, tw = self.tile_h, self.tile_w
        prio = [int(self.age[y // th:(y + h - 1) // th + 1, x // tw:(x + w - 1) // tw + 1].max())
                for x, y, w, h, _, _, _ in tab]
        keep, used = [], 0
        for i in sorted(range(len(tab)), key=lambda i: -prio[i]):
            cost = self.band_cost + tab[i][6]
            if keep and used + cost > budget:
                continue
            keep.append(i)
            used += cost
        return sorted(keep)
