"""SimLink: bandwidth/latency model, seeded fault statistics, stalls, device reset mid-stream."""
import math

import pytest

from tinygl.firmware import tglwire as w
from tinygl.hostsim.board import SimBoard
from tinygl.hostsim.clock import SimClock
from tinygl.hostsim.link import Faults, SimLink


class RecordingBoard:
    """Just enough of SimBoard for SimLink: records what reaches the device and when."""

    def __init__(self):
        self.clock = SimClock()
        self.got = bytearray()
        self.arrivals = []
        self.resets = []
        self.on_upstream = None

    def feed(self, data):
        self.got += data
        self.arrivals.append((self.clock.now_us, len(data)))

    def reset(self):
        self.resets.append(len(self.got))


def run_out(link, board, seconds=100.0):
    board.clock.run_until(board.clock.now_us + int(seconds * 1e6))


def test_bandwidth_and_latency():
    board = RecordingBoard()
    link = SimLink(board, bytes_per_s=100_000, latency_s=0.002, chunk=64)
    link.write(bytes(1000))
    run_out(link, board, 1)
    # 16 chunks of 64 bytes (the last 40): chunk k arrives after (64 (k+1)) / 100 kB/s + 2 ms.
    times = [t for t, _ in board.arrivals]
    assert times[0] == 640 + 2000
    assert times[-1] == 10_000 + 2000
    assert bytes(board.got) == bytes(1000)
    assert link.clock() == pytest.approx(1.0)


def test_bad_link_parameters_are_clear_errors():
    with pytest.raises(ValueError, match="probability"):
        SimLink(RecordingBoard(), down=Faults(drop_rate=1.5))
    with pytest.raises(ValueError, match="bytes_per_s"):
        SimLink(RecordingBoard(), bytes_per_s=0)
    link = SimLink(RecordingBoard())
    link.close()
    with pytest.raises(OSError):
        link.write(b"x")


def test_read_times_out_in_simulated_time():
    board = RecordingBoard()
    link = SimLink(board)
    t0 = link.clock()
    assert link.read(10, 0.25) == b""
    assert link.clock() - t0 == pytest.approx(0.25)


def stream(seed, faults, n=200_000):
    board = RecordingBoard()
    link = SimLink(board, seed=seed, down=faults, bytes_per_s=10e6, chunk=1024)
    payload = bytes(range(256)) * (n // 256)
    link.write(payload)
    run_out(link, board)
    return payload, bytes(board.got), link.stats["down"]


def within(count, n, p, sigmas=5):
    return abs(count - n * p) <= sigmas * math.sqrt(n * p * (1 - p)) + 1


def test_fault_rates_and_determinism():
    faults = Faults(flip_rate=1e-3, drop_rate=0.01, dup_rate=0.005)
    sent, got_a, st = stream(7, faults)
    _, got_b, st_b = stream(7, faults)
    _, got_c, _ = stream(8, faults)
    assert got_a == got_b and st == st_b                 # same seed: same bytes, same statistics
    assert got_a != got_c
    n = len(sent)
    assert within(st.flipped, n, 1e-3) and within(st.dropped, n, 0.01) and within(st.duplicated, n, 0.005 * 0.99)
    assert len(got_a) == n - st.dropped + st.duplicated
    # Every flip changes exactly one bit: compare on a flip-only link byte by byte.
    sent, got, st = stream(3, Faults(flip_rate=1e-3))
    diff = [bin(a ^ b).count("1") for a, b in zip(sent, got) if a != b]
    assert len(diff) == st.flipped and set(diff) == {1}


def test_stalls_delay_delivery():
    board = RecordingBoard()
    link = SimLink(board, bytes_per_s=1e6, latency_s=0, chunk=100, down=Faults(stall_prob=1.0, stall_s=0.01))
    link.write(bytes(300))
    run_out(link, board, 1)
    # Each chunk waits 10 ms before it goes: arrivals at 10.1, 20.2, 30.3 ms.
    assert [t for t, _ in board.arrivals] == [10_100, 20_200, 30_300]
    assert link.stats["down"].stalls == 3


def test_device_reset_after_n_bytes():
    board = RecordingBoard()
    link = SimLink(board, down=Faults(reset_after=(150, 400)))
    link.write(bytes(500))
    run_out(link, board, 1)
    assert board.resets == [150, 400] and len(board.got) == 500


def test_device_reset_at_a_simulated_time():
    board = RecordingBoard()
    link = SimLink(board, down=Faults(reset_at_s=(0.5,)))
    link.read(1, 0.4)
    assert board.resets == []
    link.read(1, 0.2)
    assert board.resets == [0] and link.stats["down"].resets == 1


def hello_info(link, session):
    link.write(w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, session)))
    parser = w.Parser(512)
    for _ in range(50):
        for ptype, _f, _s, payload in parser.packets(link.read(256, 0.05)):
            if ptype == w.INFO:
                info = w.unpack_info(payload)
                if info["session"] == session:
                    return info
    return None


def test_hello_info_through_firmware_and_reset_mid_frame():
    with SimBoard("pico-st7789") as board:
        link = SimLink(board, seed=1)
        info = hello_info(link, 42)
        assert info["width"] == 240 and info["board"] == "pico-st7789"
        assert info["flags"] & w.INFO_BOOT == 0
        # A device reset mid-frame: the firmware reboots and announces it with INFO(BOOT).
        board_boots = board.boots
        link.down.faults.reset_after = (link.down.stats.delivered + 1000,)
        rect = w.build_packet(w.RECT, 0, w.pack_rect_header(0, 0, 240, 4, w.ENC_RAW) + bytes(240 * 4 * 2))
        link.write(rect)
        parser = w.Parser(512)
        boot_info = None
        for _ in range(40):
            for ptype, _f, _s, payload in parser.packets(link.read(256, 0.05)):
                if ptype == w.INFO and w.unpack_info(payload)["flags"] & w.INFO_BOOT:
                    boot_info = w.unpack_info(payload)
        assert board.boots == board_boots + 1 and boot_info is not None
        link.close()


def test_firmware_survives_a_noisy_link():
    """1 bit error in 10^4 bytes and 1 % dropped bytes: the device rejects what is damaged (CRC),
    NAKs, and keeps answering; nothing raises."""
    with SimBoard("pico-st7789") as board:
        link = SimLink(board, seed=11, down=Faults(flip_rate=1e-4, drop_rate=0.01))
        assert hello_info(link, 7) is not None or hello_info(link, 8) is not None
        for i in range(40):
            link.write(w.build_packet(w.PING, i, w.pack_ping(i)))
        parser = w.Parser(512)
        kinds = []
        for _ in range(40):
            kinds += [t for t, _f, _s, _p in parser.packets(link.read(512, 0.05))]
        ps = board.device.parser
        assert link.stats["down"].dropped > 0 and ps.errors() > 0
        assert w.NAK in kinds and w.PONG in kinds


from hypothesis import given, settings, strategies as st  # noqa: E402


@settings(max_examples=30, deadline=None)
@given(writes=st.lists(st.binary(min_size=1, max_size=300), min_size=1, max_size=8), chunk=st.integers(1, 128),
       bps=st.sampled_from([9_600, 150_000, 1e6]))
def test_clean_link_delivers_everything_in_order(writes, chunk, bps):
    board = RecordingBoard()
    link = SimLink(board, chunk=chunk, bytes_per_s=bps, latency_s=0.003)
    for data in writes:
        link.write(data)
    total = sum(map(len, writes))
    run_out(link, board, total / bps + 1)
    assert bytes(board.got) == b"".join(writes)
    times = [t for t, _ in board.arrivals]
    assert times == sorted(times) and times[-1] >= total * 1e6 / bps + 3000 - 1
