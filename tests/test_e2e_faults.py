"""End to end under fault injection: SimDisplay -> SimLink with faults -> firmware in hostsim -> glass.

Issue 4: with bit errors, dropped bytes, duplicated bytes and device resets mid-frame, on every
board config, the glass equals the host's last frame once the link has recovered (for bit errors
and duplicates: after every show()), and no show() that reported "match" left a wrong pixel.
The expected CRC is always tinygl.frame_crc32 of the frame the test built, read back from the
simulated panel's GRAM (hostsim), never from the host's own bookkeeping.
"""
import numpy as np
import pytest

import tinygl
from tinygl.firmware import tglwire as w
from tinygl.hostsim.link import Faults
from tinygl.display.sim import SimDisplay
from tinygl.gl.framebuffer import frame_crc32
from tinygl.link import codec
from tinygl.link.encoder import Encoder
from tinygl.link.errors import LinkTimeout

BOARDS = ["pico-st7789", "pico-ili9341", "esp32s3-st7789"]
LINK = dict(bytes_per_s=180_000)  # USB CDC through MicroPython's stdin, as in the issue


def animation(h, w_, n, seed=0, noise=False):
    """A gradient background (RLE-friendly; noise if ``noise``: a full frame of RAW), then per
    frame a moving noise square and one changed row: partial updates of every encoding."""
    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[:h, :w_]
    fb = ((xx * 31 // w_) << 11 | (yy * 63 // h) << 5 | 7).astype(np.uint16)
    if noise:
        fb = rng.integers(0, 65536, (h, w_), dtype=np.uint16)
    yield fb.copy()
    for k in range(1, n):
        x0, y0 = (23 * k) % (w_ - 32), (17 * k) % (h - 32)
        fb[y0:y0 + 32, x0:x0 + 32] = rng.integers(0, 65536, (32, 32), dtype=np.uint16)
        fb[(5 * k) % h, :] = 0xF800 + k
        yield fb.copy()


def show_checked(d, fb):
    """show(); a reported "match" must be true on the glass at that moment."""
    st = d.show(fb)
    if st["status"] == "match":
        assert d.board.crc32() == frame_crc32(fb), "show() reported match but the glass differs"
    return st


def settle(d, fb, tries=3):
    """Clean-link show()s of the last frame until the glass holds it (it must within ``tries``)."""
    for _ in range(tries):
        show_checked(d, fb)
        if d.board.crc32() == frame_crc32(fb):
            return
    raise AssertionError("glass never caught up with the last frame")


@pytest.mark.parametrize("rotation", [0, 1, 2, 3])
@pytest.mark.parametrize("board", BOARDS)
def test_bit_errors_every_frame_exact(board, rotation):
    """1 bit error in 10^4 bytes both ways: every frame lands exactly while the faults run."""
    flips = Faults(flip_rate=1e-4)
    with SimDisplay(board, seed=11 + rotation, down=flips, up=Faults(flip_rate=1e-4), **LINK) as d:
        d.set_rotation(rotation)
        for fb in animation(d.height, d.width, 3, seed=rotation, noise=True):
            st = show_checked(d, fb)
            assert st["status"] == "match" and d.board.crc32() == frame_crc32(fb)
        assert d.link.stats["down"].flipped > 0


@pytest.mark.parametrize("board", BOARDS)
def test_duplicated_bytes_every_frame_exact(board):
    with SimDisplay(board, seed=5, down=Faults(dup_rate=1e-3), up=Faults(dup_rate=1e-3), **LINK) as d:
        d.set_rotation(BOARDS.index(board) + 1)
        for fb in animation(d.height, d.width, 4, seed=2):
            show_checked(d, fb)
            assert d.board.crc32() == frame_crc32(fb)
        assert d.link.stats["down"].duplicated > 0


@pytest.mark.parametrize("board", BOARDS)
def test_one_percent_dropped_bytes_shrink_bands_then_grow_back(board):
    """1 % of the bytes lost: no 2 KB packet survives (0.99^2062 ~ 1e-9); the host cuts its
    bands until packets get through, and grows them back once the link is clean."""
    with SimDisplay(board, seed=7, **LINK) as d:
        d.set_rotation(BOARDS.index(board))
        frames = list(animation(d.height, d.width, 6, seed=3))
        show_checked(d, frames[0])
        d.link.down.faults.drop_rate = 0.01
        shrinks = 0
        for fb in frames[1:4]:
            st = show_checked(d, fb)
            shrinks += st["shrinks"]
            assert st["status"] == "match" and d.board.crc32() == frame_crc32(fb)
        assert shrinks > 0 and d.session.payload_cap <= 256
        assert d.link.stats["down"].dropped > 0
        d.link.down.faults.drop_rate = 0.0
        rng = np.random.default_rng(1)
        for fb in frames[4:]:  # 18 kB of noise: ~300 small packets, every 16 clean ACKs double the cap
            fb[:96, :96] = rng.integers(0, 65536, (96, 96), dtype=np.uint16)
            show_checked(d, fb)
        assert d.board.crc32() == frame_crc32(frames[-1])
        assert d.session.payload_cap == d.info["max_payload"]


def test_drops_from_the_first_frame_on_cost_retransmissions_not_the_link():
    """A hard case: 1 % drops from the handshake on (no packet was ever clean)."""
    with SimDisplay("pico-st7789", seed=1, down=Faults(drop_rate=0.01), **LINK) as d:
        for fb in animation(d.height, d.width, 3, seed=4):
            st = show_checked(d, fb)
            assert st["status"] == "match" and st["retransmits"] > 0


@pytest.mark.parametrize("board", BOARDS)
def test_device_reset_mid_frame_then_glass_equals_last_frame(board):
    with SimDisplay(board, seed=2, **LINK) as d:
        frames = list(animation(d.height, d.width, 4, seed=5))
        show_checked(d, frames[0])
        show_checked(d, frames[1])
        d.link.down.faults.reset_after = (d.link.stats["down"].delivered + 700,)
        st = show_checked(d, frames[2])
        assert d.board.boots == 2 and st["resets"] == 1 and st["full"]
        assert d.board.crc32() == frame_crc32(frames[2])
        show_checked(d, frames[3])
        assert d.board.crc32() == frame_crc32(frames[3])


def test_reset_mid_frame_under_drops():
    """A reset while 1 % of the bytes are lost: the BOOT INFO (or NAK 3) still gets the host to
    re-handshake and send the whole frame."""
    with SimDisplay("pico-ili9341", seed=4, **LINK) as d:
        frames = list(animation(d.height, d.width, 4, seed=6))
        show_checked(d, frames[0])
        d.link.down.faults.drop_rate = 0.01
        d.link.down.faults.reset_after = (d.link.stats["down"].delivered + 300,)
        for fb in frames[1:3]:
            show_checked(d, fb)
        assert d.board.boots == 2
        d.link.down.faults.drop_rate = 0.0
        settle(d, frames[3])


def test_frame_cut_off_by_a_dead_link_is_resent_in_full(monkeypatch):
    """The link dies mid-frame (LinkTimeout); once it is back, the next show() re-handshakes and
    the glass holds the frame, although the host's copy had already taken it. (Protocol v1, whose
    small RECT packets let 900 bytes draw part of the frame; a v2 RECTS packet is larger.)"""
    monkeypatch.setattr(w, "MAX_VERSION", 1)
    with SimDisplay("esp32s3-st7789", seed=3, ack_timeout=0.05, max_retries=3, **LINK) as d:
        frames = list(animation(d.height, d.width, 3, seed=7))
        show_checked(d, frames[0])
        deliver, budget = d.link.down.deliver, [900]

        def dying(data):  # the first 900 bytes of the next frame arrive, then nothing does
            n = min(len(data), budget[0])
            budget[0] -= n
            if n:
                deliver(data[:n])
        d.link.down.deliver = dying
        t0 = d.link.clock()
        with pytest.raises(LinkTimeout, match="esp32s3-st7789"):
            d.show(frames[1])
        assert d.link.clock() - t0 <= 0.05 * 4 + 0.05  # bounded: (max_retries + 1) * ack_timeout
        assert d.board.crc32() not in (frame_crc32(frames[0]), frame_crc32(frames[1]))  # half drawn
        d.link.down.deliver = deliver
        show_checked(d, frames[1])  # the same frame again: must not be skipped as "already sent"
        assert d.board.crc32() == frame_crc32(frames[1])
        show_checked(d, frames[2])
        assert d.board.crc32() == frame_crc32(frames[2])


def test_recut_pieces_draw_the_same_pixels():
    """Encoder.split: the pieces of a band fit the smaller payload and decode (tglwire's
    reference decoders, through codec.decode) to the band's pixels of the frame."""
    rng = np.random.default_rng(8)
    frame = np.repeat(rng.integers(0, 65536, (60, 12), dtype=np.uint16), 4, axis=1)  # 60x48, runs of 4
    frame[20:30, :] = rng.integers(0, 65536, (10, 48), dtype=np.uint16)
    enc = Encoder(48, 60, 2048)
    for payload in enc.encode(frame).payloads():
        x, y, bw, bh, _ = w.unpack_rect_header(payload)
        for cap in (64, 100, 333):
            drawn = np.full((60, 48), 0xDEAD, np.uint16)
            for piece in enc.split(frame, w.RECT, payload, cap):
                assert len(piece) <= cap
                px, py, pw, ph, penc = w.unpack_rect_header(piece)
                drawn[py:py + ph, px:px + pw] = codec.decode(penc, piece[w.RECT_HEADER_SIZE:], pw, ph)
            assert np.array_equal(drawn[y:y + bh, x:x + bw], frame[y:y + bh, x:x + bw])
            drawn[y:y + bh, x:x + bw] = 0xDEAD
            assert (drawn == 0xDEAD).all()  # nothing outside the band


def test_cube_example_under_drops_matches_every_frame():
    """The book's cube through the whole stack at 180 kB/s with 1 % drops and bit errors."""
    from tinygl import app
    with SimDisplay("pico-st7789", seed=9, down=Faults(drop_rate=0.01, flip_rate=1e-4), **LINK) as d:
        gl = tinygl.create_context(d.width, d.height)
        fb = None
        for fb in app.frames(app.load_example("cube"), gl, 3):
            st = show_checked(d, fb)
            assert st["status"] == "match"
        assert d.board.crc32() == frame_crc32(fb)
