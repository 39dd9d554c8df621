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
