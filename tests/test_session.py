"""Session + LinkDisplay against the scripted FakeDevice: handshake, go-back-N, faults, resets, events."""
import numpy as np
import pytest

from tinygl.firmware import tglwire as w
from link_fakes import FakeDevice, FakeLink
from tinygl.display.base import LinkDisplay
from tinygl.input import EventKind
from tinygl.link.errors import FrameMismatchError, LinkTimeout, ProtocolVersionError
from tinygl.link.session import Session


def frames(h=32, wd=48, n=4, seed=0):
    rng = np.random.default_rng(seed)
    fb = np.zeros((h, wd), np.uint16)
    out = []
    for i in range(n):
        x, y = int(rng.integers(0, wd - 8)), int(rng.integers(0, h - 8))
        fb[y:y + 8, x:x + 8] = rng.integers(0, 65536, (8, 8), dtype=np.uint16)
        fb[i % h, :] = 0x07E0
        out.append(fb.copy())
    return out


def make(dev=None, **kw):
    dev = dev or FakeDevice()
    link = FakeLink(dev)
    return dev, link, LinkDisplay(link, name="fake0", ack_timeout=0.1, max_retries=4, **kw)


def test_handshake_reports_device():
    dev, link, disp = make()
    assert (disp.width, disp.height) == (48, 32)
    assert disp.info["board"] == "fake-board" and disp.info["max_payload"] == 256
    hello = link.written[0]
    assert hello[2] == w.HELLO and w.unpack_hello(hello[10:18])[:2] == (w.MIN_VERSION, w.MAX_VERSION) == (1, 2)


def test_version_mismatch_is_refused_with_both_versions():
    with pytest.raises(ProtocolVersionError, match="v3..v3.*v1..v2"):
        make(FakeDevice(version=3))


def test_silent_device_times_out_in_bounded_time():
    dev = FakeDevice()
    link = FakeLink(dev)
    link.silent_after = 0
    s = Session(link, name="/dev/ttyFAKE", ack_timeout=0.2, max_retries=3)
    with pytest.raises(LinkTimeout, match="/dev/ttyFAKE.*INFO"):
        s.handshake()
    assert link.t <= 4 * 0.2 + 1e-9


def test_garbage_device_times_out_with_counts():
    class Garbage(FakeLink):
        def read(self, max_bytes, timeout):
            self.t += 0.01
            return bytes((i * 37 + int(self.t * 100)) & 0xFF for i in range(64)) + b"TG\x81\x00"
    link = Garbage(FakeDevice())
    s = Session(link, name="garbage", ack_timeout=0.1, max_retries=2)
    with pytest.raises(LinkTimeout, match="0 valid packets"):
        s.handshake()
    assert link.t < 0.5


def test_frames_arrive_exactly_and_unchanged_frame_is_cheap():
    dev, link, disp = make()
    for fb in frames():
        st = disp.show(fb)
        assert np.array_equal(dev.panel, fb)
        assert st["status"] == "match" and st["retransmits"] == 0
    st = disp.show(fb)
    assert st["rects"] == 0 and st["bytes_sent"] == 14 + 8  # FRAME_END only


def test_measured_link_makes_packets_dearer():
    dev, link, disp = make(FakeDevice(width=96, height=64))
    assert disp.session.rtt > 0
    before = disp.encoder.packet_cost
    rng = np.random.default_rng(8)
    disp.show(rng.integers(0, 65536, (64, 96), dtype=np.uint16))  # 12 kB raw: a rate sample
    assert disp.throughput > 0 and disp.encoder.packet_cost > before


def test_window_and_rx_buffer_are_respected():
    dev = FakeDevice(max_payload=256, window=3, rx=500)
    link = FakeLink(dev)
    inflight = []

    def hook(i, data):
        if data[2] == w.RECT:
            inflight.append(w.seq_diff(data[4] | data[5] << 8, dev.expected) + 1)
    link.on_write = hook
    disp = LinkDisplay(link, ack_timeout=0.1)
    rng = np.random.default_rng(1)
    fb = rng.integers(0, 65536, (32, 48), dtype=np.uint16)
    disp.show(fb)
    assert np.array_equal(dev.panel, fb)
    assert max(inflight) == 2  # 215-byte RAW band packets: 500 bytes of rx buffer hold only 2
    dev.rx = 100000
    disp.session.info["rx_buffer_bytes"] = 100000
    inflight.clear()
    disp.show(fb ^ np.uint16(0x5555))
    assert max(inflight) == 3  # now the window (3) is the limit


@pytest.mark.parametrize("fault", ["drop_down", "corrupt_down", "dup_down", "drop_up", "corrupt_up"])
@pytest.mark.parametrize("index", [2, 3, 5, 8])
def test_single_faults_recover_exactly(fault, index):
    dev, link, disp = make()
    getattr(link, fault).add(link.n_down + index if fault.endswith("down") else link.n_up + index)
    total_rtx = 0
    for fb in frames(n=3, seed=index):
        st = disp.show(fb)
        total_rtx += st["retransmits"]
        assert np.array_equal(dev.panel, fb)
    if fault in ("drop_down", "corrupt_down"):
        assert total_rtx > 0
    # the device never drew a packet twice or out of order
    seqs = [s for _, s in dev.processed]
    assert seqs == list(range(len(seqs)))


def test_lost_frame_done_is_recovered_by_duplicate_frame_end():
    dev, link, disp = make()
    disp.show(frames(n=1)[0])
    # drop every FRAME_DONE once: find it by type in the device's outbox
    orig = dev.handle
    dropped = []

    def handle(ptype, seq, payload):
        orig(ptype, seq, payload)
        for i, pkt in enumerate(dev.outbox):
            if pkt[2] == w.FRAME_DONE and not dropped:
                dropped.append(dev.outbox.pop(i))
    dev.handle = handle
    fb = frames(n=2)[1]
    st = disp.show(fb)
    assert dropped and st["retransmits"] >= 1 and st["status"] == "match"


def test_stall_mid_frame_raises_link_timeout():
    dev, link, disp = make()
    link.silent_after = link.n_down + 2
    rng = np.random.default_rng(2)
    t0 = link.t
    with pytest.raises(LinkTimeout, match="fake0"):
        disp.show(rng.integers(0, 65536, (32, 48), dtype=np.uint16))
    assert link.t - t0 <= (4 + 2) * 0.1 + 1e-6


def test_device_reset_mid_frame_resends_full_frame():
    dev, link, disp = make()
    fs = frames(n=3)
    disp.show(fs[0])

    def hook(i, data):
        if i == reset_at:
            dev.boot()  # power cycle: panel goes black, device announces BOOT
    reset_at = link.n_down + 2
    link.on_write = hook
    st = disp.show(fs[1])
    assert st["resets"] == 1 and st["full"]
    assert np.array_equal(dev.panel, fs[1])
    st = disp.show(fs[2])
    assert st["resets"] == 0 and not st["full"] and np.array_equal(dev.panel, fs[2])


def test_nak_not_handshaken_triggers_rehandshake():
    dev, link, disp = make()
    disp.show(frames(n=1)[0])
    dev.handshaken = False  # device forgot us silently (e.g. restarted without a BOOT INFO)
    dev.panel[:] = 0
    fb = frames(n=2)[1]
    st = disp.show(fb)
    assert st["resets"] == 1 and np.array_equal(dev.panel, fb)


def test_crc_mismatch_full_refresh_then_error():
    dev, link, disp = make()
    fs = frames(n=3)
    disp.show(fs[0])
    dev.corrupt_panel_once = True
    st = disp.show(fs[1])
    assert st["full"] and st["status"] == "match"
    dev.corrupt_panel_always = True
    with pytest.raises(FrameMismatchError, match="even after a full refresh"):
        disp.show(fs[2])


def test_unchecked_device_reports_unchecked():
    dev, link, disp = make(FakeDevice(checks_crc=False))
    assert disp.show(frames(n=1)[0])["status"] == "unchecked"


def test_events_deduplicated_in_order_and_acked():
    dev, link, disp = make()
    dev.event(w.EV_TOUCH_DOWN, 10, 20, 900)
    dev.event(w.EV_TOUCH_MOVE, 11, 21, 850)
    link.drop_up.add(link.n_up + 2)  # the third event is lost the first time
    dev.event(w.EV_BUTTON_DOWN, 1)
    dev.event(w.EV_JOYSTICK, -32767, 5)
    got = list(disp.events())
    assert [e.kind for e in got] == [EventKind.TOUCH_DOWN, EventKind.TOUCH_MOVE]
    assert (got[0].x, got[0].y, got[0].pressure) == (10, 20, 900)
    dev.resend_events()  # the device's 250 ms re-send: only the unacknowledged ones
    got = list(disp.events())
    assert [(e.kind, e.button, e.x) for e in got] == [(EventKind.BUTTON_DOWN, 1, 0), (EventKind.JOYSTICK, -1, -32767)]
    dev.resend_events()
    link._deliver()
    assert dev.unacked_events == []
    assert list(disp.events()) == []


def test_reset_while_idle_is_recovered_by_events_and_controls():
    dev, link, disp = make()
    fb = frames(n=1)[0]
    disp.show(fb)
    dev.boot()                     # unsolicited BOOT INFO waits in the pipe
    assert list(disp.events()) == []
    disp.set_backlight(10)         # goes through on the new session
    assert dev.processed[-1][0] == w.BACKLIGHT
    st = disp.show(fb)
    assert st["full"] and np.array_equal(dev.panel, fb)
    assert disp.session.counters["resets"] == 1


def test_ping_backlight_sleep_rotation():
    dev, link, disp = make()
    assert 0 < disp.ping() < 0.1
    disp.set_backlight(128)
    disp.sleep(True)
    assert [t for t, _ in dev.processed] == [w.PING, w.BACKLIGHT, w.SLEEP]
    disp.set_rotation(1)
    assert (disp.width, disp.height) == (32, 48)
    fb = np.full((48, 32), 0xF800, np.uint16)
    disp.show(fb)
    assert np.array_equal(dev.panel, fb)
    with pytest.raises(ValueError, match="32x48"):
        disp.show(np.zeros((32, 48), np.uint16))
    with pytest.raises(ValueError):
        disp.set_backlight(300)


def test_lossy_link_recuts_unacked_bands_and_grows_back():
    """Each of the first RECT writes lost: the cap halves, the bands in flight are re-cut and
    renumbered, the device still draws every seq once and in order and ends with the exact
    frame; clean frames afterwards grow the cap back to the device's max_payload."""
    dev, link, disp = make(FakeDevice(width=96, height=64, max_payload=1024, window=8))
    rng = np.random.default_rng(4)
    link.drop_down.update(range(link.n_down, link.n_down + 40, 2))  # every other write, for a while
    fb = rng.integers(0, 65536, (64, 96), dtype=np.uint16)  # 12 kB of RAW: 1 kB bands
    st = disp.show(fb)
    assert np.array_equal(dev.panel, fb) and st["status"] == "match"
    assert st["shrinks"] > 0 and disp.session.counters["splits"] > 0
    seqs = [s for _, s in dev.processed]
    assert seqs == list(range(len(seqs)))
    for k in range(4):
        fb = rng.integers(0, 65536, (64, 96), dtype=np.uint16)
        disp.show(fb)
        assert np.array_equal(dev.panel, fb)
    assert disp.session.payload_cap == 1024
