"""tinygl wire protocol v1 and v2: packet framing, constants, reference RLE and DELTA codecs and payload helpers.

One module for both ends of the link: it runs unchanged on CPython (host, imported as
``from tinygl.firmware import tglwire``) and MicroPython (device, imported as ``import tglwire``), so
host and board cannot drift apart. No numpy, no dataclasses, no annotations. The byte layouts
are documented in docs/protocol.md.
"""
import array
import struct

try:
    from micropython import const
except ImportError:  # CPython
    def const(x):
        return x

try:
    from zlib import crc32
except ImportError:  # MicroPython
    from binascii import crc32

MIN_VERSION = const(1)  # the protocol versions this module speaks (both ends use it)
MAX_VERSION = const(2)  # v2 adds RECTS (several rectangles in one packet)

# --- framing ---------------------------------------------------------------------------
MAGIC0 = const(0x54)  # "T"
MAGIC1 = const(0x47)  # "G"
HEADER_SIZE = const(10)  # magic(2) type(1) flags(1) seq(2) length(2) hcheck(2)
TRAILER_SIZE = const(4)  # crc32 of header + payload
OVERHEAD = const(14)
SEQ_MOD = const(0x10000)

# --- host -> device packet types ------------------------------------------------------------
HELLO = const(0x01)
UP_ACK = const(0x02)
RECT = const(0x10)
FRAME_END = const(0x11)
RECTS = const(0x12)  # v2 only
BACKLIGHT = const(0x20)
ROTATION = const(0x21)
SLEEP = const(0x22)
PING = const(0x23)

# --- device -> host packet types ------------------------------------------------------------
INFO = const(0x81)
ACK = const(0x82)
NAK = const(0x83)
FRAME_DONE = const(0x84)
PONG = const(0x85)
ERROR = const(0x86)
EVENT = const(0x90)

# Host->device types that are sequenced (go-back-N); HELLO and UP_ACK are not.
SEQUENCED_TYPES = (RECT, FRAME_END, RECTS, BACKLIGHT, ROTATION, SLEEP, PING)

# --- RECT encodings and their bits in INFO.encodings ------------------------------------
ENC_RAW = const(0)
ENC_RLE = const(1)
ENC_SOLID = const(2)
ENC_DELTA = const(3)  # v1 extension: only sent to devices announcing ENCMASK_DELTA
ENCMASK_RAW = const(1)
ENCMASK_RLE = const(2)
ENCMASK_SOLID = const(4)
ENCMASK_DELTA = const(8)
ENC_TDELTA = const(4)  # v2 extension: only in v2 sessions with devices announcing ENCMASK_TDELTA
ENCMASK_TDELTA = const(16)  # announced only by a device that keeps a shadow frame
ENC_HDELTA = const(5)  # extension: only sent to devices announcing ENCMASK_HDELTA
ENCMASK_HDELTA = const(32)
RECT_HEADER_SIZE = const(9)  # <HHHHB x, y, w, h, encoding
RECTS_ENTRY_SIZE = const(11)  # <HHHHBH x, y, w, h, encoding, data length: one rectangle of a RECTS

# --- INFO -------------------------------------------------------------------------------------
INFO_BOOT = const(1)  # sent unsolicited after boot/reset
INFO_CHECKS_CRC = const(2)  # device keeps a shadow frame and checks FRAME_END CRCs
INFO_REFUSED = const(4)  # answer to a HELLO whose version range the device cannot speak
PIXFMT_RGB565_BE = const(1)
INPUT_TOUCH = const(1)
INPUT_JOYSTICK = const(2)
INPUT_BUTTONS = const(4)
INFO_FIXED_SIZE = const(21)  # <BBHHBBIHBBBI, then three u8-length strings

# --- NAK reasons ----------------------------------------------------------------------------
NAK_CORRUPT = const(1)
NAK_OUT_OF_ORDER = const(2)
NAK_NOT_HANDSHAKEN = const(3)

# --- FRAME_DONE status ------------------------------------------------------------------------
DONE_MATCH = const(0)
DONE_MISMATCH = const(1)
DONE_UNCHECKED = const(2)

# --- ERROR codes --------------------------------------------------------------------------------
ERR_BAD_PAYLOAD = const(1)  # payload too short / malformed for its type
ERR_RECT_BOUNDS = const(2)  # rectangle outside the current logical panel
ERR_RLE = const(3)  # RLE or DELTA stream overruns or underfills w*h
ERR_ENCODING = const(4)  # unknown or unsupported encoding
ERR_UNKNOWN_TYPE = const(5)  # unknown packet type
ERR_BAD_VALUE = const(6)  # e.g. rotation > 3

# --- EVENT kinds ---------------------------------------------------------------------------------
EV_TOUCH_DOWN = const(1)
EV_TOUCH_MOVE = const(2)
EV_TOUCH_UP = const(3)
EV_JOYSTICK = const(4)
EV_BUTTON_DOWN = const(5)
EV_BUTTON_UP = const(6)
EV_BUTTON_LONG = const(7)

# --- defaults and limits ------------------------------------------------------------------------
DEFAULT_MAX_PAYLOAD = const(2048)
DEFAULT_WINDOW = const(4)
DEFAULT_RX_BUFFER = const(8192)
UPSTREAM_MAX_PAYLOAD = const(512)  # device -> host payloads never exceed this
# What a host accepts in INFO (docs/protocol.md "Bounds"): the largest glass of the supported
# controllers is 240x320 (ST7789 and ILI9341 frame memory), a RECT payload must hold its header
# and one pixel, the length field is 16 bits, the window and credits are u8.
MAX_SIDE = const(320)
MAX_PIXELS = const(76800)
MIN_MAX_PAYLOAD = const(11)
MAX_MAX_PAYLOAD = const(65535)
MAX_RX_BUFFER = const(1048576)
MAX_BUTTONS = const(32)  # button indices 0..31
JOYSTICK_MAX = const(32767)  # joystick axes in -32767..32767
EVENT_QUEUE_LEN = const(16)  # unacknowledged events the device keeps
EVENT_RESEND_MS = const(250)  # device re-sends unacknowledged events this often

# --- RLE (encoding 1) -----------------------------------------------------------------------
RLE_MAX_LITERAL = const(128)  # control c < 0x80: c + 1 literal pixels
RLE_MIN_RUN = const(2)
RLE_MAX_RUN = const(129)  # control c >= 0x80: one pixel repeated c - 0x7E times

# --- DELTA (encoding 3) ---------------------------------------------------------------------
# Control byte c, predictor p (the previous pixel; 0x0000 at the rectangle's start):
#   0rrgggbb  one pixel p + (rr-2, ggg-4, bb-2) per 5/6/5 channel (never wraps)
#   10nnnnnn  p repeated n+1 times (1..64)
#   110nnnnn  n+1 literal big-endian pixels follow (1..32)
#   111nnnnn  n+1 bytes follow, each two pixels (high nibble first) p + DELTA_NIBBLES[nibble]
DELTA_MAX_REPEAT = const(64)
DELTA_MAX_LITERAL = const(32)
DELTA_MAX_PAIRS = const(32)  # bytes of one nibble run (2 pixels each)
DELTA_NIBBLE_MIN = const(4)  # the encoder starts a nibble run for >= 4 pixels
DELTA_REPEAT_BREAK = const(5)  # a nibble run stops where >= 5 pixels equal to the last begin
# (dr, dg, db) of the 16 nibble values: no change, then the one-step moves in each channel and
# along the grey/yellow/cyan/magenta diagonals, and a double green step
DELTA_NIBBLES = ((0, 0, 0), (0, 0, 1), (0, 0, -1), (0, 1, 0), (0, -1, 0), (1, 0, 0), (-1, 0, 0),
                 (0, 1, 1), (0, -1, -1), (1, 1, 0), (-1, -1, 0), (1, 0, 1), (-1, 0, -1),
                 (1, 1, 1), (-1, -1, -1), (0, 2, 0))


def _packed(dr, dg, db):
    return ((dr << 11) + (dg << 5) + db) & 0xFFFF


def _delta_tables():
    """(single, nibble): what a 0rrgggbb control byte and each nibble add to the pixel (mod 2^16),
    as arrays of u16, so the device's decoders (viper ``ptr16`` included) share these two objects."""
    single = array.array("H", bytes(256))
    for c in range(128):
        single[c] = _packed((c >> 5) - 2, ((c >> 2) & 7) - 4, (c & 3) - 2)
    nibble = array.array("H", bytes(32))
    for k in range(16):
        nibble[k] = _packed(*DELTA_NIBBLES[k])
    return single, nibble


def _nib_of_code():
    """Control byte 0rrgggbb -> the nibble with the same delta, or -1 (the encoders' table)."""
    nib_of = [-1] * 128
    for k in range(16):
        dr, dg, db = DELTA_NIBBLES[k]
        nib_of[((dr + 2) << 5) | ((dg + 4) << 2) | (db + 2)] = k
    return nib_of


DELTA_SINGLE, DELTA_NIBBLE = _delta_tables()
DELTA_NIB_OF_CODE = _nib_of_code()
DELTA_ZERO = const(0x52)  # the 0rrgggbb code of no change (rr = 2, ggg = 4, bb = 2)

# --- TDELTA (encoding 4) --------------------------------------------------------------------
# Each pixel predicted from s, the pixel the device's shadow frame holds at its position (the
# previous frame). Data: a table byte t (0..15), t 0rrgggbb codes, then control bytes c:
#   0rrgggbb  one pixel s + (rr-2, ggg-4, bb-2)
#   10nnnnnn  n+1 pixels unchanged (s) (1..64)
#   110nnnnn  n+1 literal big-endian pixels follow (1..32)
#   111nnnnn  n+1 bytes follow, each two pixels (high nibble first): s + TABLE[nibble], where
#             nibble k in 1..t is the k-th table code and 0 (or above t) means unchanged
TDELTA_MAX_TABLE = const(15)

# --- HDELTA (encoding 5) --------------------------------------------------------------------
# Each pixel predicted from the pixel ``lag`` (1 or 2) places before it in the rectangle's
# row-major stream (0x0000 before the first), its step Huffman-coded: a lag byte, code-length
# counts for lengths 1..HDELTA_MAX_LEN, the symbols in canonical order (0..127 a 0rrgggbb step,
# HDELTA_ESCAPE a literal, HDELTA_RUN + k a run of 4 << k pixels equal to their predictor), then
# the codes most significant bit first (an escape followed by the pixel's 16 bits), zero-padded
# to a whole byte.
HDELTA_MAX_LEN = const(8)
HDELTA_ESCAPE = const(128)
HDELTA_RUN = const(129)
HDELTA_RUNS = const(6)  # runs of 4, 8, .., 128 pixels
HDELTA_SYMBOLS = const(135)
HDELTA_HEADER = const(9)  # lag byte + the counts


def seq_diff(a, b):
    """Signed distance a - b of two u16 sequence numbers, in -32768..32767 (modulo 2^16)."""
    d = (a - b) & 0xFFFF
    return d - 0x10000 if d >= 0x8000 else d


def _hcheck(buf, off):
    return crc32(memoryview(buf)[off:off + 8]) & 0xFFFF


def finish_packet(buf, ptype, seq, n, flags=0):
    """Fill in header and CRC of a packet whose payload is already at buf[10:10+n]; returns its length.

    Lets callers build packets in a preallocated buffer without copying the payload.
    """
    struct.pack_into("<BBBBHH", buf, 0, MAGIC0, MAGIC1, ptype, flags, seq & 0xFFFF, n)
    struct.pack_into("<H", buf, 8, _hcheck(buf, 0))
    struct.pack_into("<I", buf, HEADER_SIZE + n, crc32(memoryview(buf)[0:HEADER_SIZE + n]) & 0xFFFFFFFF)
    return n + OVERHEAD


def build_packet(ptype, seq, payload, flags=0):
    """Return the complete framed packet (header, payload, CRC-32) as bytes."""
    n = len(payload)
    buf = bytearray(n + OVERHEAD)
    buf[HEADER_SIZE:HEADER_SIZE + n] = payload
    finish_packet(buf, ptype, seq, n, flags)
    return bytes(buf)


def check_header(buf, off):
    """Validate the 10 header bytes at buf[off:]; return the payload length, or -1 if bad magic/hcheck."""
    if len(buf) - off < HEADER_SIZE:
        return -1
    if buf[off] != MAGIC0 or buf[off + 1] != MAGIC1:
        return -1
    n, hc = struct.unpack_from("<HH", buf, off + 6)
    if hc != _hcheck(buf, off):
        return -1
    return n


CRC_CREDIT_PER_BYTE = const(2)  # CRC-32 bytes the parser may compute per byte received
CRC_CREDIT_PACKETS = const(4)  # credit saved up to this many largest packets


class Parser:
    """Streaming packet parser over one preallocated buffer.

    ``feed(data)`` copies bytes in (returns how many fit), or fill ``space()`` directly and
    ``commit(n)``; then iterate the parser for complete packets ``(ptype, flags, seq, payload)``,
    where ``payload`` is a memoryview valid until the next feed/commit/next call.
    ``packets(data)`` does both for data of any length. Bad packets are counted
    (header_errors, crc_errors, oversize_errors, skipped_bytes) and the scan resumes one byte
    after the bad packet's magic, so one corruption never loses the following packet.

    The CRC work is bounded: every received byte earns CRC_CREDIT_PER_BYTE bytes of CRC (saved
    up to CRC_CREDIT_PACKETS largest packets) and each CRC check spends its length. Forged
    headers with a valid hcheck in every few bytes would otherwise cost about 200 CRC bytes per
    byte received; without credit such a candidate is skipped (``crc_skipped``).
    """

    def __init__(self, max_payload=DEFAULT_MAX_PAYLOAD, size=0):
        self.max_payload = max_payload
        self._need = max_payload + OVERHEAD
        if size < self._need:
            size = 2 * self._need
        self.buf = bytearray(size)
        self._mv = memoryview(self.buf)
        self._start = 0
        self._end = 0
        self.packets_ok = 0
        self.header_errors = 0
        self.crc_errors = 0
        self.oversize_errors = 0
        self.skipped_bytes = 0
        self.crc_skipped = 0
        self._credit_max = CRC_CREDIT_PACKETS * self._need
        self._credit = self._credit_max

    def errors(self):
        """Total count of rejected packets (bad header, bad CRC, oversized, no CRC credit)."""
        return self.header_errors + self.crc_errors + self.oversize_errors + self.crc_skipped

    def _earn(self, n):
        c = self._credit + CRC_CREDIT_PER_BYTE * n
        self._credit = c if c < self._credit_max else self._credit_max

    def reset(self):
        """Drop any buffered bytes (e.g. on re-handshake)."""
        self._start = 0
        self._end = 0

    def buffered(self):
        """Number of received bytes not yet consumed."""
        return self._end - self._start

    def _compact(self):
        if self._start == self._end:
            self._start = 0
            self._end = 0
        elif self._start > 0 and len(self.buf) - self._end < self._need:
            n = self._end - self._start
            # slicing copies first, so the overlapping move is safe on CPython and MicroPython
            self._mv[0:n][:] = self.buf[self._start:self._end]  # into an exact view: see feed
            self._start = 0
            self._end = n

    def space(self):
        """A writable memoryview of the free buffer space (read straight into it, then commit)."""
        self._compact()
        return self._mv[self._end:]

    def commit(self, n):
        """Account for n bytes written into space()."""
        self._end += n
        self._earn(n)

    def feed(self, data):
        """Copy as much of data as fits; return the number of bytes taken."""
        self._compact()
        n = len(data)
        free = len(self.buf) - self._end
        if n > free:
            n = free
        # into a view of exactly the target: MicroPython's slice store into the whole buffer would
        # also memmove the rest of it onto itself (about 20 ms per cube frame on a Pico)
        self._mv[self._end:self._end + n][:] = data[:n] if n < len(data) else data
        self._end += n
        self._earn(n)
        return n

    def next_packet(self):
        """Return the next complete valid packet as (ptype, flags, seq, payload memoryview), or None."""
        buf = self.buf
        end = self._end
        s = self._start
        while True:
            # find the magic; a lone trailing "T" is kept, it may start a packet
            while s < end:
                if buf[s] == MAGIC0 and (s + 1 == end or buf[s + 1] == MAGIC1):
                    break
                s += 1
                self.skipped_bytes += 1
            if end - s < HEADER_SIZE:
                self._start = s
                return None
            n = check_header(buf, s)
            if n < 0:
                self.header_errors += 1
                s += 1
                self.skipped_bytes += 1
                continue
            if n > self.max_payload:
                self.oversize_errors += 1
                s += 1
                self.skipped_bytes += 1
                continue
            total = n + OVERHEAD
            if end - s < total:
                self._start = s
                return None
            body = HEADER_SIZE + n
            if self._credit < body:
                self.crc_skipped += 1
                s += 1
                self.skipped_bytes += 1
                continue
            self._credit -= body
            want = struct.unpack_from("<I", buf, s + body)[0]
            if crc32(self._mv[s:s + body]) & 0xFFFFFFFF != want:
                self.crc_errors += 1
                s += 1
                self.skipped_bytes += 1
                continue
            self._start = s + total
            self.packets_ok += 1
            seq = buf[s + 4] | (buf[s + 5] << 8)
            return buf[s + 2], buf[s + 3], seq, self._mv[s + HEADER_SIZE:s + body]

    def __iter__(self):
        return self

    def __next__(self):
        p = self.next_packet()
        if p is None:
            raise StopIteration
        return p

    def packets(self, data):
        """Generator: feed all of data, yielding every complete packet found on the way."""
        mv = memoryview(data)
        off = 0
        total = len(data)
        while True:
            if off < total:
                off += self.feed(mv[off:])
            p = self.next_packet()
            if p is None:
                if off >= total:
                    return
                continue
            yield p


# --- RLE reference codec ------------------------------------------------------------------------
def rle_encode(px):
    """Reference RLE of big-endian 16-bit pixels (bytes-like, even length) -> bytearray.

    Greedy and canonical: at each pixel, a run of >= 2 equal pixels becomes a repeat (up to 129);
    otherwise a literal extends until the next run of >= 2 begins or 128 pixels are reached.
    The host's fast encoder (tinygl/link/codec.py) must produce exactly these bytes.
    """
    n = len(px) // 2
    out = bytearray()
    i = 0
    while i < n:
        a = px[2 * i]
        b = px[2 * i + 1]
        r = 1
        while i + r < n and r < RLE_MAX_RUN and px[2 * (i + r)] == a and px[2 * (i + r) + 1] == b:
            r += 1
        if r >= RLE_MIN_RUN:
            out.append(0x7E + r)
            out.append(a)
            out.append(b)
            i += r
            continue
        j = i + 1
        while j < n and j - i < RLE_MAX_LITERAL:
            if j + 1 < n and px[2 * j] == px[2 * j + 2] and px[2 * j + 1] == px[2 * j + 3]:
                break
            j += 1
        out.append(j - i - 1)
        out.extend(px[2 * i:2 * j])
        i = j
    return out


def rle_runs(data, off, end):
    """Generator over the RLE stream data[off:end]: yields (pos, count, literal).

    literal True: ``count`` pixels are the 2*count bytes at data[pos:]; False: the pixel at
    data[pos:pos+2] repeated ``count`` times. Raises ValueError if a run overruns ``end``.
    Decoders stream these straight to the panel without expanding the whole rectangle.
    """
    while off < end:
        c = data[off]
        off += 1
        if c < 0x80:
            k = c + 1
            if off + 2 * k > end:
                raise ValueError("RLE literal overruns payload")
            yield off, k, True
            off += 2 * k
        else:
            if off + 2 > end:
                raise ValueError("RLE run overruns payload")
            yield off, c - 0x7E, False
            off += 2


def rle_decode(data, npixels):
    """Reference decoder: RLE bytes -> bytearray of exactly npixels big-endian pixels.

    Raises ValueError if the stream is malformed or does not decode to exactly npixels.
    """
    out = bytearray(2 * npixels)
    o = 0
    for pos, k, literal in rle_runs(data, 0, len(data)):
        if o + 2 * k > 2 * npixels:
            raise ValueError("RLE decodes to more than %d pixels" % npixels)
        if literal:
            out[o:o + 2 * k] = data[pos:pos + 2 * k]
        else:
            out[o:o + 2 * k] = bytes(data[pos:pos + 2]) * k
        o += 2 * k
    if o != 2 * npixels:
        raise ValueError("RLE decodes to %d pixels, expected %d" % (o // 2, npixels))
    return out


# --- DELTA reference codec ----------------------------------------------------------------------
def delta_code(a, b):
    """The 0rrgggbb control byte that turns pixel a into pixel b, or -1 if the step is too large."""
    dr = (b >> 11) - (a >> 11)
    dg = ((b >> 5) & 63) - ((a >> 5) & 63)
    db = (b & 31) - (a & 31)
    if -2 <= dr <= 1 and -4 <= dg <= 3 and -2 <= db <= 1:
        return ((dr + 2) << 5) | ((dg + 4) << 2) | (db + 2)
    return -1


def _nibble(a, b):
    c = delta_code(a, b)
    return DELTA_NIB_OF_CODE[c] if c >= 0 else -1


def delta_encode(px):
    """Reference DELTA of big-endian 16-bit pixels (bytes-like, even length) -> bytearray.

    Greedy and canonical, at each pixel with predictor p: a repeat if >= 2 pixels equal p (up
    to 64); else a nibble run if >= DELTA_NIBBLE_MIN pixels each step by a DELTA_NIBBLES delta
    (an even count up to 64, stopping where >= DELTA_REPEAT_BREAK pixels equal to the last
    begin); else one 0rrgggbb pixel if the step fits; else a literal up to the next pixel that
    steps by a 0rrgggbb delta (at most 32). The host's fast encoder must produce these bytes.
    """
    n = len(px) // 2
    v = [(px[2 * i] << 8) | px[2 * i + 1] for i in range(n)]
    out = bytearray()
    p = 0
    i = 0
    while i < n:
        r = 0
        while i + r < n and r < DELTA_MAX_REPEAT and v[i + r] == p:
            r += 1
        if r >= 2:
            out.append(0x80 | (r - 1))
            i += r
            continue
        run = 0
        q = p
        while i + run < n and run < 2 * DELTA_MAX_PAIRS and _nibble(q, v[i + run]) >= 0:
            if run and v[i + run] == q:
                k = 1
                while k < DELTA_REPEAT_BREAK and i + run + k < n and v[i + run + k] == q:
                    k += 1
                if k >= DELTA_REPEAT_BREAK:
                    break
            q = v[i + run]
            run += 1
        if run >= DELTA_NIBBLE_MIN:
            pairs = run // 2
            out.append(0xE0 | (pairs - 1))
            for _ in range(pairs):
                hi = _nibble(p, v[i])
                lo = _nibble(v[i], v[i + 1])
                out.append((hi << 4) | lo)
                p = v[i + 1]
                i += 2
            continue
        c = delta_code(p, v[i])
        if c >= 0:
            out.append(c)
            p = v[i]
            i += 1
            continue
        k = i + 1
        while k < n and k - i < DELTA_MAX_LITERAL and delta_code(v[k - 1], v[k]) < 0:
            k += 1
        out.append(0xC0 | (k - i - 1))
        out.extend(px[2 * i:2 * k])
        p = v[k - 1]
        i = k
    return out


def _delta_op_pixels(c, data, pos, end, o, npixels, name):
    """Pixels of the DELTA/TDELTA operation with control byte c whose data starts at pos; raises
    ValueError if that data passes end or the pixels pass npixels (o bytes decoded so far)."""
    if c < 0x80:
        k = 1
    elif c < 0xC0:
        k = (c & 63) + 1
    elif c < 0xE0:
        k = (c & 31) + 1
        if pos + 2 * k > end:
            raise ValueError("%s literal overruns payload" % name)
    else:
        if pos + (c & 31) + 1 > end:
            raise ValueError("%s nibble run overruns payload" % name)
        k = 2 * ((c & 31) + 1)
    if o + 2 * k > 2 * npixels:
        raise ValueError("%s decodes to more than %d pixels" % (name, npixels))
    return k


def delta_decode(data, npixels):
    """Reference decoder: DELTA bytes -> bytearray of exactly npixels big-endian pixels.

    Raises ValueError if the stream is cut off or does not decode to exactly npixels.
    """
    out = bytearray(2 * npixels)
    o = 0
    p = 0
    pos = 0
    end = len(data)
    while pos < end:
        c = data[pos]
        pos += 1
        k = _delta_op_pixels(c, data, pos, end, o, npixels, "DELTA")
        if c < 0x80:
            p = (p + DELTA_SINGLE[c]) & 0xFFFF
            out[o] = p >> 8
            out[o + 1] = p & 0xFF
        elif c < 0xC0:
            for j in range(o, o + 2 * k, 2):
                out[j] = p >> 8
                out[j + 1] = p & 0xFF
        elif c < 0xE0:
            out[o:o + 2 * k] = data[pos:pos + 2 * k]
            pos += 2 * k
            p = (out[o + 2 * k - 2] << 8) | out[o + 2 * k - 1]
        else:
            for j in range(o, o + 2 * k, 4):
                b = data[pos]
                pos += 1
                p = (p + DELTA_NIBBLE[b >> 4]) & 0xFFFF
                out[j] = p >> 8
                out[j + 1] = p & 0xFF
                p = (p + DELTA_NIBBLE[b & 15]) & 0xFFFF
                out[j + 2] = p >> 8
                out[j + 3] = p & 0xFF
        o += 2 * k
    if o != 2 * npixels:
        raise ValueError("DELTA decodes to %d pixels, expected %d" % (o // 2, npixels))
    return out


# --- TDELTA reference codec ----------------------------------------------------------------------
def tdelta_table(v, s):
    """The nibble table (0rrgggbb codes) TDELTA's encoder picks for pixels v over shadow pixels
    s: the up to 15 most frequent steps other than none, by count, then by code."""
    hist = [0] * 128
    for a, b in zip(s, v):
        c = delta_code(a, b)
        if c >= 0:
            hist[c] += 1
    hist[DELTA_ZERO] = 0
    order = sorted((-hist[c], c) for c in range(128) if hist[c])
    return [c for _, c in order[:TDELTA_MAX_TABLE]]


def tdelta_encode(px, prev):
    """Reference TDELTA of big-endian 16-bit pixels ``px`` over the shadow's pixels ``prev``
    at the same positions (bytes-like, same even length) -> bytearray.

    Greedy and canonical, as delta_encode with the predictor s = prev's pixel: unchanged if >= 2
    pixels equal s (up to 64); else a nibble run if >= DELTA_NIBBLE_MIN pixels step from s by a
    table code or not at all (an even count up to 64, stopping where >= DELTA_REPEAT_BREAK
    unchanged pixels begin); else one 0rrgggbb pixel; else a literal up to the next pixel that
    steps from s by a 0rrgggbb delta (at most 32). The host's fast encoder must produce these bytes.
    """
    n = len(px) // 2
    v = [(px[2 * i] << 8) | px[2 * i + 1] for i in range(n)]
    s = [(prev[2 * i] << 8) | prev[2 * i + 1] for i in range(n)]
    table = tdelta_table(v, s)
    nib_of = [-1] * 128
    nib_of[DELTA_ZERO] = 0
    for k, c in enumerate(table):
        nib_of[c] = k + 1
    out = bytearray([len(table)] + table)

    def nib(i):
        c = delta_code(s[i], v[i])
        return nib_of[c] if c >= 0 else -1

    i = 0
    while i < n:
        r = 0
        while i + r < n and r < DELTA_MAX_REPEAT and v[i + r] == s[i + r]:
            r += 1
        if r >= 2:
            out.append(0x80 | (r - 1))
            i += r
            continue
        run = 0
        while i + run < n and run < 2 * DELTA_MAX_PAIRS and nib(i + run) >= 0:
            if run and v[i + run] == s[i + run]:
                k = 1
                while k < DELTA_REPEAT_BREAK and i + run + k < n and v[i + run + k] == s[i + run + k]:
                    k += 1
                if k >= DELTA_REPEAT_BREAK:
                    break
            run += 1
        if run >= DELTA_NIBBLE_MIN:
            pairs = run // 2
            out.append(0xE0 | (pairs - 1))
            for _ in range(pairs):
                out.append((nib(i) << 4) | nib(i + 1))
                i += 2
            continue
        c = delta_code(s[i], v[i])
        if c >= 0:
            out.append(c)
            i += 1
            continue
        k = i + 1
        while k < n and k - i < DELTA_MAX_LITERAL and delta_code(s[k], v[k]) < 0:
            k += 1
        out.append(0xC0 | (k - i - 1))
        out.extend(px[2 * i:2 * k])
        i = k
    return out


def tdelta_decode(data, prev):
    """Reference decoder: TDELTA bytes over the shadow's big-endian pixels ``prev`` (the
    rectangle's, row-major) -> bytearray of as many pixels. ValueError if the table or an
    operation is cut off or the stream does not decode to exactly that many pixels."""
    npixels = len(prev) // 2
    end = len(data)
    if end < 1 or data[0] > TDELTA_MAX_TABLE or 1 + data[0] > end:
        raise ValueError("TDELTA table missing, too long or cut off")
    addend = [0] * 16
    for k in range(data[0]):
        addend[k + 1] = DELTA_SINGLE[data[1 + k] & 0x7F]
    out = bytearray(2 * npixels)
    o = 0
    pos = 1 + data[0]
    while pos < end:
        c = data[pos]
        pos += 1
        k = _delta_op_pixels(c, data, pos, end, o, npixels, "TDELTA")
        if c >= 0xC0 and c < 0xE0:
            out[o:o + 2 * k] = data[pos:pos + 2 * k]
            pos += 2 * k
        else:
            for j in range(o, o + 2 * k, 2):
                q = (prev[j] << 8) | prev[j + 1]
                if c < 0x80:
                    q = (q + DELTA_SINGLE[c]) & 0xFFFF
                elif c >= 0xE0:
                    b = data[pos + ((j - o) >> 2)]
                    q = (q + addend[(b >> 4) if (j - o) & 2 == 0 else (b & 15)]) & 0xFFFF
                out[j] = q >> 8
                out[j + 1] = q & 0xFF
            if c >= 0xE0:
                pos += k >> 1
        o += 2 * k
    if o != 2 * npixels:
        raise ValueError("TDELTA decodes to %d pixels, expected %d" % (o // 2, npixels))
    return out


# --- HDELTA reference codec ----------------------------------------------------------------------
def _huffman_depths(counts):
    """Huffman code lengths of >= 2 weights sorted ascending (two queues: a leaf goes first on
    equal weight; the host's fast encoder builds the same tree)."""
    n = len(counts)
    weight = list(counts) + [0] * (n - 1)
    parent = [0] * (2 * n - 1)
    li, ii = 0, n
    for nxt in range(n, 2 * n - 1):
        pair = []
        for _ in range(2):
            if li < n and (ii >= nxt or weight[li] <= weight[ii]):
                pair.append(li)
                li += 1
            else:
                pair.append(ii)
                ii += 1
        weight[nxt] = weight[pair[0]] + weight[pair[1]]
        parent[pair[0]] = parent[pair[1]] = nxt
    depth = [0] * (2 * n - 1)
    for k in range(2 * n - 3, -1, -1):
        depth[k] = depth[parent[k]] + 1
    return depth[:n]


def hdelta_lengths(hist):
    """Code length per symbol (HDELTA_SYMBOLS counts -> lengths, 0 = unused): Huffman's over the
    used symbols ordered by (count, symbol); while a code is longer than HDELTA_MAX_LEN the
    counts are halved (rounding up, the order kept) and the tree rebuilt; one symbol gets 1 bit."""
    used = sorted((hist[c], c) for c in range(HDELTA_SYMBOLS) if hist[c])
    lengths = [0] * HDELTA_SYMBOLS
    if len(used) == 1:
        lengths[used[0][1]] = 1
    elif used:
        counts = [k for k, _ in used]
        while True:
            depth = _huffman_depths(counts)
            if max(depth) <= HDELTA_MAX_LEN:
                break
            counts = [(k + 1) >> 1 for k in counts]
        for (_, c), d in zip(used, depth):
            lengths[c] = d
    return lengths


def _hdelta_symbols(v, lag):
    """(symbol, first pixel) of each code: greedy, the longest run (of 4 << k) where >= 4 pixels
    equal their predictor, else the pixel's step or an escape."""
    out = []
    n = len(v)
    i = 0
    while i < n:
        r = 0
        while i + r < n and r < 4 << (HDELTA_RUNS - 1) and v[i + r] == (v[i + r - lag] if i + r >= lag else 0):
            r += 1
        if r >= 4:
            k = 0
            while 8 << k <= r:
                k += 1
            out.append((HDELTA_RUN + k, i))
            i += 4 << k
            continue
        c = delta_code(v[i - lag] if i >= lag else 0, v[i])
        out.append((c if c >= 0 else HDELTA_ESCAPE, i))
        i += 1
    return out


def hdelta_encode(px, lag=0):
    """Reference HDELTA of big-endian 16-bit pixels ``px`` with predictor ``lag`` -> bytearray
    (lag 0: of lag 1 and lag 2 the shorter stream, lag 1 on a tie), with hdelta_lengths' code
    of its steps, symbols listed by (length, symbol). The host's fast encoder must produce these
    bytes."""
    n = len(px) // 2
    v = [(px[2 * i] << 8) | px[2 * i + 1] for i in range(n)]
    best = None
    for lag in (lag,) if lag else (1, 2):
        syms = _hdelta_symbols(v, lag)
        hist = [0] * HDELTA_SYMBOLS
        for c, _ in syms:
            hist[c] += 1
        lengths = hdelta_lengths(hist)
        bits = sum(lengths[c] + (16 if c == HDELTA_ESCAPE else 0) for c, _ in syms)
        size = HDELTA_HEADER + sum(1 for k in lengths if k) + (bits + 7) // 8
        if best is None or size < best[0]:
            best = (size, lag, syms, lengths)
    _, lag, syms, lengths = best
    order = sorted((lengths[c], c) for c in range(HDELTA_SYMBOLS) if lengths[c])
    counts = [0] * (HDELTA_MAX_LEN + 1)
    for k, _ in order:
        counts[k] += 1
    code = [0] * HDELTA_SYMBOLS
    nxt, prev_len = 0, 1
    for k, c in order:
        nxt <<= k - prev_len
        prev_len = k
        code[c] = nxt
        nxt += 1
    out = bytearray([lag] + counts[1:] + [c for _, c in order])
    acc, nbits = 0, 0
    for c, i in syms:
        acc = (acc << lengths[c]) | code[c]
        nbits += lengths[c]
        if c == HDELTA_ESCAPE:
            acc = (acc << 16) | v[i]
            nbits += 16
        while nbits >= 8:
            nbits -= 8
            out.append((acc >> nbits) & 0xFF)
        acc &= (1 << nbits) - 1
    if nbits:
        out.append((acc << (8 - nbits)) & 0xFF)
    return out


def hdelta_decode(data, npixels):
    """Reference decoder: HDELTA bytes -> bytearray of ``npixels`` big-endian pixels. ValueError
    if the lag, the counts (more codes than fit) or a symbol is bad, a code is unassigned, or the
    codes of exactly npixels pixels do not end in the stream's last byte."""
    end = len(data)
    if end < HDELTA_HEADER or data[0] not in (1, 2):
        raise ValueError("HDELTA header missing or lag not 1 or 2")
    lag = data[0]
    codes = {}
    pos = HDELTA_HEADER
    nxt = 0
    for k in range(1, HDELTA_MAX_LEN + 1):
        m = data[k]
        if nxt + m > (1 << k) or pos + m > end:
            raise ValueError("HDELTA code lengths overfull or symbols cut off")
        for c in data[pos:pos + m]:
            if c >= HDELTA_SYMBOLS:
                raise ValueError("HDELTA symbol %d out of range" % c)
            codes[(k, nxt)] = c
            nxt += 1
        pos += m
        nxt <<= 1
    bits = 8 * (end - pos)
    start_bit = 8 * pos

    def take(b, k):
        if b + k > start_bit + bits:
            raise ValueError("HDELTA codes run past the stream")
        x = 0
        for j in range(b, b + k):
            x = (x << 1) | ((data[j >> 3] >> (7 - (j & 7))) & 1)
        return x

    out = bytearray(2 * npixels)
    b = start_bit
    i = 0
    while i < npixels:
        k, x = 0, 0
        while True:
            k += 1
            if k > HDELTA_MAX_LEN:
                raise ValueError("HDELTA code not assigned")
            x = (x << 1) | take(b, 1)
            b += 1
            if (k, x) in codes:
                break
        c = codes[(k, x)]
        run = 4 << (c - HDELTA_RUN) if c >= HDELTA_RUN else 1
        if i + run > npixels:
            raise ValueError("HDELTA run past the rectangle's %d pixels" % npixels)
        for i in range(i, i + run):
            if c == HDELTA_ESCAPE:
                q = take(b, 16)
                b += 16
            else:
                j = 2 * (i - lag)
                q = (((out[j] << 8) | out[j + 1] if i >= lag else 0) + (DELTA_SINGLE[c] if c < HDELTA_ESCAPE else 0)) & 0xFFFF
            out[2 * i] = q >> 8
            out[2 * i + 1] = q & 0xFF
        i += 1
    if (b + 7) >> 3 != end:
        raise ValueError("HDELTA stream has %d bytes after its last code" % (end - ((b + 7) >> 3)))
    return out


# --- payload helpers ------------------------------------------------------------------------------
def _need(payload, n, what):
    if len(payload) < n:
        raise ValueError("%s payload too short: %d < %d bytes" % (what, len(payload), n))


def pack_hello(min_version, max_version, session):
    return struct.pack("<HHI", min_version, max_version, session & 0xFFFFFFFF)


def unpack_hello(p):
    _need(p, 8, "HELLO")
    return struct.unpack_from("<HHI", p, 0)


def pack_up_ack(next_seq):
    return struct.pack("<H", next_seq & 0xFFFF)


def unpack_up_ack(p):
    _need(p, 2, "UP_ACK")
    return struct.unpack_from("<H", p, 0)[0]


def pack_rect_header(x, y, w, h, encoding):
    return struct.pack("<HHHHB", x, y, w, h, encoding)


def unpack_rect_header(p):
    """RECT payload -> (x, y, w, h, encoding); the pixel data starts at RECT_HEADER_SIZE."""
    _need(p, RECT_HEADER_SIZE, "RECT")
    return struct.unpack_from("<HHHHB", p, 0)


def pack_rects_entry(x, y, w, h, encoding, n):
    """The 11-byte header of one rectangle inside a RECTS payload; its n data bytes follow it."""
    return struct.pack("<HHHHBH", x, y, w, h, encoding, n)


def rects_entries(p):
    """Generator over a RECTS payload: (x, y, w, h, encoding, data_offset, data_end) per rectangle,
    in order. Raises ValueError where an entry header or its data runs past the payload."""
    off = 0
    end = len(p)
    while off < end:
        if off + RECTS_ENTRY_SIZE > end:
            raise ValueError("RECTS entry header truncated at byte %d" % off)
        x, y, w, h, enc, n = struct.unpack_from("<HHHHBH", p, off)
        off += RECTS_ENTRY_SIZE
        if off + n > end:
            raise ValueError("RECTS entry data (%d bytes) overruns the payload" % n)
        yield x, y, w, h, enc, off, off + n
        off += n


def pack_frame_end(frame_no, frame_crc):
    return struct.pack("<II", frame_no & 0xFFFFFFFF, frame_crc & 0xFFFFFFFF)


def unpack_frame_end(p):
    _need(p, 8, "FRAME_END")
    return struct.unpack_from("<II", p, 0)


def pack_u8(value):
    """Payload of BACKLIGHT (level), ROTATION (0..3) and SLEEP (1 sleep, 0 wake)."""
    return struct.pack("<B", value)


def unpack_u8(p):
    _need(p, 1, "u8")
    return p[0]


def pack_ping(token):
    return struct.pack("<I", token & 0xFFFFFFFF)


def unpack_ping(p):
    _need(p, 4, "PING")
    return struct.unpack_from("<I", p, 0)[0]


def _pack_str(s):
    b = s.encode("utf-8")[:255]
    return bytes((len(b),)) + b


def pack_info(flags, width, height, rotation, rx_buffer_bytes, max_payload, window,
              encodings, inputs, session, firmware, board, panel,
              version=MIN_VERSION, pixel_format=PIXFMT_RGB565_BE, versions=None):
    """INFO payload; ``versions`` (min, max) the device speaks, appended after the strings
    (a device without them speaks ``version`` only)."""
    lo, hi = versions if versions is not None else (version, version)
    return (struct.pack("<BBHHBBIHBBBI", version, flags, width, height, rotation, pixel_format,
                        rx_buffer_bytes, max_payload, window, encodings, inputs,
                        session & 0xFFFFFFFF)
            + _pack_str(firmware) + _pack_str(board) + _pack_str(panel) + bytes((lo, hi)))


def negotiate(host_min, host_max, dev_min=MIN_VERSION, dev_max=MAX_VERSION):
    """The highest version both ranges contain, or 0 if they do not overlap."""
    v = host_max if host_max < dev_max else dev_max
    return v if v >= host_min and v >= dev_min else 0


def _decode_text(b):
    try:
        return bytes(b).decode("utf-8")
    except (UnicodeError, ValueError):
        raise ValueError("invalid UTF-8 text")


def unpack_info(p):
    """INFO payload -> dict with the field names of docs/protocol.md; ValueError if malformed."""
    _need(p, INFO_FIXED_SIZE, "INFO")
    f = struct.unpack_from("<BBHHBBIHBBBI", p, 0)
    info = {"version": f[0], "flags": f[1], "width": f[2], "height": f[3], "rotation": f[4],
            "pixel_format": f[5], "rx_buffer_bytes": f[6], "max_payload": f[7], "window": f[8],
            "encodings": f[9], "inputs": f[10], "session": f[11]}
    off = INFO_FIXED_SIZE
    for key in ("firmware", "board", "panel"):
        if off >= len(p):
            raise ValueError("INFO payload truncated in string %r" % key)
        n = p[off]
        off += 1
        if off + n > len(p):
            raise ValueError("INFO payload truncated in string %r" % key)
        info[key] = _decode_text(p[off:off + n])
        off += n
    if off + 2 <= len(p):
        info["min_version"], info["max_version"] = p[off], p[off + 1]
    elif off < len(p):
        raise ValueError("INFO payload truncated in its version range")
    else:  # a device from before version negotiation: it speaks what it announced
        info["min_version"] = info["max_version"] = info["version"]
    return info


def pack_ack(next_seq, credits):
    return struct.pack("<HB", next_seq & 0xFFFF, credits)


def unpack_ack(p):
    _need(p, 3, "ACK")
    return struct.unpack_from("<HB", p, 0)


def pack_nak(next_seq, reason):
    return struct.pack("<HB", next_seq & 0xFFFF, reason)


def unpack_nak(p):
    _need(p, 3, "NAK")
    return struct.unpack_from("<HB", p, 0)


def pack_frame_done(frame_no, device_crc, status):
    return struct.pack("<IIB", frame_no & 0xFFFFFFFF, device_crc & 0xFFFFFFFF, status)


def unpack_frame_done(p):
    _need(p, 9, "FRAME_DONE")
    return struct.unpack_from("<IIB", p, 0)


def pack_pong(token, ticks_ms):
    return struct.pack("<II", token & 0xFFFFFFFF, ticks_ms & 0xFFFFFFFF)


def unpack_pong(p):
    _need(p, 8, "PONG")
    return struct.unpack_from("<II", p, 0)


def pack_error(code, seq, text):
    return struct.pack("<BH", code, seq & 0xFFFF) + text.encode("utf-8")[:UPSTREAM_MAX_PAYLOAD - 3]


def unpack_error(p):
    """ERROR payload -> (code, seq, text); undecodable text is replaced, never raised."""
    _need(p, 3, "ERROR")
    code, seq = struct.unpack_from("<BH", p, 0)
    try:
        text = _decode_text(p[3:])
    except ValueError:
        text = repr(bytes(p[3:]))
    return code, seq, text


# EVENT: <BI kind, timestamp_ms, then per kind
_EVENT_FORMATS = {
    EV_TOUCH_DOWN: "<hhH", EV_TOUCH_MOVE: "<hhH", EV_TOUCH_UP: "<hhH",
    EV_JOYSTICK: "<hh",
    EV_BUTTON_DOWN: "<B", EV_BUTTON_UP: "<B", EV_BUTTON_LONG: "<B",
}


def pack_event(kind, timestamp_ms, *fields):
    """EVENT payload: touch kinds take (x, y, pressure), joystick (x, y), button kinds (index,)."""
    fmt = _EVENT_FORMATS.get(kind)
    if fmt is None:
        raise ValueError("unknown event kind %d" % kind)
    return struct.pack("<BI", kind, timestamp_ms & 0xFFFFFFFF) + struct.pack(fmt, *fields)


def unpack_event(p):
    """EVENT payload -> (kind, timestamp_ms, fields tuple); ValueError on unknown kind or short payload."""
    _need(p, 5, "EVENT")
    kind, ts = struct.unpack_from("<BI", p, 0)
    fmt = _EVENT_FORMATS.get(kind)
    if fmt is None:
        raise ValueError("unknown event kind %d" % kind)
    _need(p, 5 + struct.calcsize(fmt), "EVENT")
    return kind, ts, struct.unpack_from(fmt, p, 5)
