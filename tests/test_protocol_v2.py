"""Protocol v2 (RECTS: several rectangles per packet) end to end, and both directions of
interoperability with v1: a v2 host with a v1-only device, a v1 host with the v2 firmware."""
import numpy as np
import pytest

from tinygl.firmware import tglwire as w
from link_fakes import FakeDevice, FakeLink
from tinygl.display.base import LinkDisplay
from tinygl.display.sim import SimDisplay
from tinygl.gl.framebuffer import frame_crc32
from tinygl.hostsim.link import Faults
from tinygl.link.encoder import Encoder


def sparse_frames(h, wd, n, seed=0):
    """A gradient, then per frame 20 small scattered changes (many rectangles a frame)."""
    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[:h, :wd]
    fb = ((xx * 31 // wd) << 11 | (yy * 63 // h) << 5 | 7).astype(np.uint16)
    out = [fb.copy()]
    for _ in range(1, n):
        for _ in range(20):
            x, y = int(rng.integers(0, wd - 6)), int(rng.integers(0, h - 4))
            fb[y:y + 3, x:x + 5] = rng.integers(0, 65536, (3, 5), dtype=np.uint16)
        out.append(fb.copy())
    return out


def test_v2_through_the_firmware_sends_fewer_packets_and_lands_exactly():
    with SimDisplay("pico-st7789", bytes_per_s=1_000_000) as d:
        assert d.session.version == 2 and d.info["max_version"] == 2
        for k, fb in enumerate(sparse_frames(240, 240, 5)):
            st = d.show(fb)
            assert st["status"] == "match" and d.board.crc32() == frame_crc32(fb)
            if k:
                assert st["rects"] >= 20 and st["packets"] * 5 <= st["rects"]


def test_v2_host_with_a_v1_only_device_sends_rect_packets():
    dev = FakeDevice(width=96, height=64, version=1)  # ignores HELLO's range, speaks v1 only
    link = FakeLink(dev)
    disp = LinkDisplay(link, name="v1dev", ack_timeout=0.1, max_retries=4)
    assert disp.session.version == 1
    for fb in sparse_frames(64, 96, 4, seed=2):
        st = disp.show(fb)
        assert st["status"] == "match" and np.array_equal(dev.panel, fb)
        assert st["packets"] == st["rects"]
    sent_types = {pkt[2] for pkt in link.written if len(pkt) >= w.HEADER_SIZE and pkt[:2] == b"TG"}
    assert w.RECTS not in sent_types and w.RECT in sent_types


def test_v1_host_with_the_v2_firmware(monkeypatch):
    """A host that only knows v1 (HELLO 1..1, RECT packets) gets v1 from the v2 firmware."""
    monkeypatch.setattr(w, "MAX_VERSION", 1)
    with SimDisplay("pico-ili9341", bytes_per_s=1_000_000) as d:
        assert d.session.version == 1 and d.info["version"] == 1 and d.info["max_version"] == 2
        for fb in sparse_frames(d.height, d.width, 3, seed=4):
            st = d.show(fb)
            assert st["status"] == "match" and d.board.crc32() == frame_crc32(fb)
            assert st["packets"] == st["rects"]


def test_v1_device_refuses_rects_it_was_not_offered():
    """RECTS in a v1 session is an unknown type to the firmware: ERROR, nothing drawn."""
    with SimDisplay("pico-st7789") as d:
        monkey = Encoder(240, 240, version=2)
        d.session.handshake()  # v2 session...
        d.board.device.version = 1  # ...that the device believes is v1
        ptype, payload = monkey.encode(np.full((240, 240), 0x1234, np.uint16)).packets[0]
        d.session.send(ptype, payload)
        d.session.flush()
        d.session.poll(0.05)
        assert [e[0] for e in d.session.device_errors] == [w.ERR_UNKNOWN_TYPE]


def test_v2_under_loss_recuts_rects_packets():
    """Drops and bit errors: RECTS packets in flight are re-cut to the halved payload cap (their
    entries re-encoded from the frame) and every frame still lands exactly."""
    faults = Faults(drop_rate=2e-4, flip_rate=2e-4)
    with SimDisplay("pico-st7789", seed=3, bytes_per_s=1_000_000, down=faults) as d:
        for fb in sparse_frames(240, 240, 8, seed=5):
            st = d.show(fb)
            if st["status"] == "match":
                assert d.board.crc32() == frame_crc32(fb)
        d.show(fb)
        assert d.board.crc32() == frame_crc32(fb)
        assert d.session.counters["shrinks"] > 0 and d.link.stats["down"].dropped > 0


@pytest.mark.parametrize("cap", [40, 100, 700])
def test_split_rects_payload_draws_the_same_pixels(cap):
    from tinygl.link import codec

    frame = sparse_frames(64, 96, 2, seed=7)[1]
    enc = Encoder(96, 64, 2048, version=2)
    enc.encode(sparse_frames(64, 96, 1, seed=7)[0])
    ef = enc.encode(frame)
    for ptype, payload in ef.packets:
        want = np.full((64, 96), 0xDEAD, np.uint16)
        for x, y, bw, bh, e, a, b in w.rects_entries(payload):
            want[y:y + bh, x:x + bw] = frame[y:y + bh, x:x + bw]
        got = np.full((64, 96), 0xDEAD, np.uint16)
        for piece in enc.split(frame, ptype, payload, cap):
            assert len(piece) <= cap
            for x, y, bw, bh, e, a, b in w.rects_entries(piece):
                got[y:y + bh, x:x + bw] = codec.decode(e, piece[a:b], bw, bh)
        assert np.array_equal(got, want)
