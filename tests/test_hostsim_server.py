"""hostsim's StreamServer as a serial port: one owner at a time, a leaving client never costs the
next one its connection, IPv6 literals, a warning when it listens on every interface."""
import socket
import time

import pytest

from tinygl.firmware import tglwire as w
from tinygl.hostsim.board import SimBoard
from tinygl.hostsim.link import StreamServer


@pytest.fixture
def served():
    board = SimBoard("pico-st7789")
    logs = []
    server = StreamServer(board, listen="socket://127.0.0.1:0", log=logs.append).start()
    yield server, logs
    server.stop()
    board.close()


def connect(url):
    host, port = url[len("socket://"):].rsplit(":", 1)
    fam = socket.AF_INET6 if host.startswith("[") else socket.AF_INET
    s = socket.socket(fam)
    s.settimeout(3)
    s.connect((host.strip("[]"), int(port)))
    return s


def handshake(sock, sid):
    """HELLO -> the INFO answering it (LookupError if the connection ends first)."""
    sock.sendall(w.build_packet(w.HELLO, 0, w.pack_hello(1, w.MAX_VERSION, sid)))
    parser = w.Parser(w.UPSTREAM_MAX_PAYLOAD)
    deadline = time.monotonic() + 3
    while time.monotonic() < deadline:
        data = sock.recv(4096)
        if not data:
            raise LookupError("connection closed")
        for ptype, _, _, payload in parser.packets(data):
            if ptype == w.INFO and w.unpack_info(payload)["session"] == sid:
                return w.unpack_info(payload)
    raise LookupError("no INFO")


def test_second_client_is_refused_while_the_first_owns_the_board(served):
    server, logs = served
    a = connect(server.url)
    assert handshake(a, 1)["session"] == 1
    b = connect(server.url)
    assert b.recv(100) == b""  # closed at once, never half-served
    assert server.refused == 1 and "refused" in logs[-1] and "in use" in logs[-1]
    assert handshake(a, 2)["session"] == 2  # the owner keeps the board
    a.close()
    b.close()


def test_a_client_that_leaves_with_bytes_pending_never_costs_the_next_one(served):
    """The old client sends and closes just as the new one connects: the server reads the old
    one's last bytes and its close first, then gives the board to the new one (it used to
    recv on the closed socket from a stale select list and drop the new client)."""
    server, logs = served
    for k in range(6):
        old = connect(server.url)
        assert handshake(old, 100 + k)
        old.sendall(w.build_packet(w.PING, 0, w.pack_ping(k)))
        old.close()
        new = connect(server.url)
        assert handshake(new, 200 + k)["session"] == 200 + k
        new.close()
    assert server.refused == 0


def test_ipv6_literal_and_every_interface_warning():
    board = SimBoard("pico-st7789")
    logs = []
    try:
        server = StreamServer(board, listen="socket://[::1]:0", log=logs.append).start()
        assert server.url.startswith("socket://[::1]:")
        s = connect(server.url)
        assert handshake(s, 5)["session"] == 5
        s.close()
        server.stop()
        assert logs == []
        server = StreamServer(board, listen="socket://0.0.0.0:0", log=logs.append)
        server.stop()
        assert "every network interface" in logs[0]
    finally:
        board.close()


@pytest.mark.parametrize("url", ["socket://::1:80", "socket://[::1]:99999", "socket://host", "tcp://a:1"])
def test_bad_listen_urls_are_value_errors(url):
    board = SimBoard("pico-st7789")
    try:
        with pytest.raises(ValueError, match="socket://"):
            StreamServer(board, listen=url)
    finally:
        board.close()


def test_fault_spec_parses_both_directions_and_names_bad_keys():
    from tinygl.hostsim.link import parse_faults

    down, up = parse_faults("flip=1e-5, drop=2e-5,stall=0.001,stall_s=0.02,reset=0.5,unplug=0.25,unplug_s=0.1")
    assert (down.flip_rate, down.drop_rate, down.stall_prob, down.reset_rate, down.unplug_rate) == \
        (1e-5, 2e-5, 0.001, 0.5, 0.25)
    assert (up.flip_rate, up.drop_rate, up.stall_s, up.reset_rate, up.unplug_rate) == (1e-5, 2e-5, 0.02, 0, 0)
    for bad in ("flips=1", "flip", "flip=x", "flip=2"):
        with pytest.raises(ValueError):
            parse_faults(bad)


def test_served_board_with_faults_still_lands_frames():
    """hostsim --faults: bit flips and drops both ways on a real socket; the host recovers and
    the glass ends up holding the last frame."""
    import numpy as np

    from tinygl.display.serial import SerialDisplay
    from tinygl.gl.framebuffer import frame_crc32
    from tinygl.hostsim.link import parse_faults

    board = SimBoard("pico-st7789")
    down, up = parse_faults("flip=2e-4,drop=2e-4")
    server = StreamServer(board, listen="socket://127.0.0.1:0", down=down, up=up, seed=3, log=lambda m: None).start()
    try:
        rng = np.random.default_rng(1)
        with SerialDisplay(server.url, ack_timeout=0.5) as d:
            fb = rng.integers(0, 65536, (240, 240), dtype=np.uint16)
            for _ in range(3):
                d.show(fb)
                fb[rng.integers(0, 200):, :40] = rng.integers(0, 65536, dtype=np.uint16)
            d.show(fb)
            d.show(fb)
            with board.lock:
                assert board.crc32() == frame_crc32(fb)
        assert server.stats["down"].flipped + server.stats["down"].dropped > 0
        assert server.stats["up"].sent > 0
    finally:
        server.stop()
        board.close()
