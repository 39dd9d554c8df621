"""ping() over lossy links: a lost PONG is recovered by a new PING; a mute device ends in LinkTimeout in bounded time."""
import pytest

from tinygl.firmware import tglwire as w
from tinygl.hostsim.link import Faults
from link_fakes import FakeDevice, FakeLink
from tinygl.display.base import LinkDisplay
from tinygl.display.sim import SimDisplay
from tinygl.link.errors import LinkTimeout

ACK_TIMEOUT, RETRIES = 0.1, 4
BUDGET = ACK_TIMEOUT * (RETRIES + 1)  # the bound every Session wait has


def make(dev=None):
    dev = dev or FakeDevice()
    link = FakeLink(dev)
    return dev, link, LinkDisplay(link, name="fake0", ack_timeout=ACK_TIMEOUT, max_retries=RETRIES)


def written_pings(link, since):
    """(seq, token) of every PING the host wrote from host write ``since`` on (probes included)."""
    return [(int.from_bytes(p[4:6], "little"), w.unpack_ping(p[10:14]))
            for p in link.written[since:] if p[2] == w.PING]


class NoPong(FakeDevice):
    """Acknowledges PING like any sequenced packet but never answers it."""

    def process(self, ptype, seq, payload):
        if ptype != w.PING:
            super().process(ptype, seq, payload)


@pytest.mark.parametrize("lost", [1, 2])
def test_lost_pongs_are_recovered_by_new_pings(lost):
    dev, link, disp = make()
    first_up, first_down = link.n_up, link.n_down
    # each PING the device processes sends PONG then ACK: drop the first ``lost`` PONGs
    link.drop_up = {first_up + 2 * k for k in range(lost)}
    t0 = link.t
    rtt = disp.ping()
    elapsed = link.t - t0
    pings = [s for t, s in dev.processed if t == w.PING]
    assert len(pings) == lost + 1 and len(set(pings)) == lost + 1      # each retry is a new seq...
    tokens = [tok for seq, tok in written_pings(link, first_down) if seq in pings]
    assert len(set(tokens)) == len(tokens) == lost + 1                 # ...and a new token
    # the round trip of the answered PING: the fake delivers it and answers within one read,
    # which costs one latency of simulated time; the retry waits are not part of it
    assert rtt == pytest.approx(link.latency)
    assert elapsed > rtt and elapsed < BUDGET
    assert disp.session.counters["timeouts"] >= lost


def test_ping_after_a_recovered_ping_is_not_answered_by_stale_pongs():
    dev, link, disp = make()
    link.drop_up = {link.n_up}
    disp.ping()
    n_pings = sum(t == w.PING for t, _ in dev.processed)
    disp.ping()
    assert sum(t == w.PING for t, _ in dev.processed) == n_pings + 1


def test_device_that_acks_but_never_pongs_times_out_within_the_budget():
    dev, link, disp = make(NoPong())
    t0 = link.t
    with pytest.raises(LinkTimeout, match="fake0.*PONG"):
        disp.ping()
    elapsed = link.t - t0
    # acknowledged at once (one latency), then exactly the retry budget of every other wait
    assert BUDGET - 1e-6 <= elapsed <= BUDGET + 2 * link.latency + 1e-9
    pings = [s for t, s in dev.processed if t == w.PING]
    assert 2 <= len(pings) <= 64 and len(set(pings)) == len(pings)


def test_silent_device_times_out_within_the_budget():
    dev, link, disp = make()
    link.silent_after = link.n_down
    t0 = link.t
    with pytest.raises(LinkTimeout, match="fake0"):
        disp.ping()
    assert link.t - t0 <= BUDGET + 1e-9
    assert not [t for t, _ in dev.processed if t == w.PING]


def test_hostsim_firmware_lost_pong_is_recovered():
    """The real firmware (hostsim) answers a re-sent duplicate PING with an ACK only; ping() must
    still get its PONG. The first PONG the board sends is dropped on its way up."""
    with SimDisplay("pico-st7789", seed=3, ack_timeout=ACK_TIMEOUT, max_retries=RETRIES,
                    up=Faults()) as d:
        upstream = d.board.on_upstream
        dropped = []

        def drop_first_pong(data):
            if not dropped and data[:2] == b"TG" and data[2] == w.PONG:
                dropped.append(data)
                return
            upstream(data)

        d.board.on_upstream = drop_first_pong
        rtt = d.ping()
        assert dropped, "the fault was not injected"
        # 1 ms latency each way plus the wire time of two 18..22-byte packets at 150 kB/s
        assert 0.002 <= rtt < 0.01
        assert d.ping() < 0.01
