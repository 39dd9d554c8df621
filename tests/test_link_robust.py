"""Host link robustness against an unlucky or hostile device (issue 12): late ACKs after a
timeout, forged or out-of-range INFO and upstream packets, bounded bookkeeping."""
import numpy as np
import pytest

from tinygl.firmware import tglwire as w
from link_fakes import FakeDevice, FakeLink
from tinygl.display.base import LinkDisplay
from tinygl.link.errors import LinkError


class UpstreamBreak(FakeLink):
    """FakeLink whose device -> host bytes stop for ``length`` seconds from host write ``at``:
    the device keeps drawing and answering, its answers arrive when the break ends."""

    def __init__(self, device, at, length):
        super().__init__(device)
        self.at, self.length = at, length
        self.until = None
        self.held = bytearray()

    def write(self, data):
        if self.n_down == self.at:
            self.until = self.t + self.length
        super().write(data)

    def _deliver(self):
        before = len(self.inbox)
        super()._deliver()
        if self.until is not None and self.t < self.until:
            self.held += self.inbox[before:]
            del self.inbox[before:]
        elif self.held:
            self.inbox[before:before] = self.held
            self.held = bytearray()

    def read(self, max_bytes, timeout):
        if self.until is not None and self.t < self.until and not self.inbox:
            self._deliver()
            self.t = min(self.t + timeout, self.until) if timeout else self.t
            return b""
        return super().read(max_bytes, timeout)


def test_acks_beyond_the_resent_window_after_a_timeout_are_accepted():
    """The upstream stops for 20 ms while 16 packets are in flight: the host times out, re-sends
    4 and then hears ACKs up to 16 ahead. Those are real (the device drew the packets), so the
    frame completes instead of every ACK counting as bogus until LinkTimeout."""
    dev = FakeDevice(width=96, height=64, max_payload=256, window=16, rx=65536)
    link = UpstreamBreak(dev, at=10 ** 9, length=0.02)
    disp = LinkDisplay(link, name="fake0", ack_timeout=0.5, max_retries=6)
    rng = np.random.default_rng(1)
    disp.show(rng.integers(0, 65536, (64, 96), dtype=np.uint16))  # measure the RTT first
    link.at = link.n_down + 3
    fb = rng.integers(0, 65536, (64, 96), dtype=np.uint16)
    st = disp.show(fb)
    assert st["timeouts"] >= 1, "the break should have caused a retransmission timeout"
    assert st["status"] == "match" and np.array_equal(dev.panel, fb)
    assert disp.session.counters["bogus_acks"] == 0
    assert link.t - link.until < 0.1  # recovered right after the break, not after seconds


def make(dev=None):
    dev = dev or FakeDevice()
    link = FakeLink(dev)
    return dev, link, LinkDisplay(link, name="fake0", ack_timeout=0.1, max_retries=4)


@pytest.mark.parametrize("field, value", [("width", 65535), ("height", 0), ("width", 321),
                                          ("max_payload", 10),
                                          ("window", 0), ("rx", 12)])
def test_out_of_range_info_is_a_link_error(field, value):
    """A hostile or broken device announcing an impossible panel or buffer is refused at once
    (no 4 GB frame buffers, no ValueError from deep inside the encoder)."""
    dev = FakeDevice(**{field: value})
    with pytest.raises(LinkError, match="impossible INFO"):
        make(dev)


def test_info_of_another_session_is_refused():
    dev, link, disp = make()
    before = dict(disp.info)
    forged = w.pack_info(0, 0, 32, 0, 8192, 256, 0, 7, 7, disp.session._sid + 1, "x", "y", "z")
    dev.outbox.append(w.build_packet(w.INFO, 0, forged))
    disp.session.poll(0.01)
    assert disp.info == before and disp.session.counters["unexpected"] == 1


def test_forged_frame_done_and_pong_floods_stay_bounded():
    """100,000 unsolicited FRAME_DONE and PONG packets keep nothing (they used to fill dicts)."""
    dev, link, disp = make()
    for i in range(100_000):
        dev.outbox.append(w.build_packet(w.FRAME_DONE, 0, w.pack_frame_done(i + 7, 0, 0)))
        dev.outbox.append(w.build_packet(w.PONG, 0, w.pack_pong(i + 99, 0)))
    link._deliver()
    while link.inbox:
        disp.session.poll(0.0)
    assert len(disp.session._frame_done) <= 1 and len(disp.session._pongs) == 0
    fb = np.ones((32, 48), np.uint16)
    assert disp.show(fb)["status"] == "match" and disp.ping() >= 0


@pytest.mark.parametrize("kind, fields", [(w.EV_TOUCH_DOWN, (-32768, 5, 1)), (w.EV_TOUCH_MOVE, (48, 5, 1)),
                                          (w.EV_TOUCH_UP, (3, 32, 0)), (w.EV_JOYSTICK, (-32768, 0)),
                                          (w.EV_BUTTON_DOWN, (200,))])
def test_out_of_range_events_never_reach_the_app(kind, fields):
    dev, link, disp = make()
    dev.event(kind, *fields)
    dev.event(w.EV_TOUCH_DOWN, 47, 31, 9)  # the edge pixel is fine
    got = list(disp.events())
    disp.session.poll(0.01)  # the UP_ACK reaches the device
    assert [(e.x, e.y) for e in got] == [(47, 31)]
    assert disp.session.counters["bad_events"] == 1
    assert dev.unacked_events == []  # both acknowledged: the device does not re-send them forever
