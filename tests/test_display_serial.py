"""SerialDisplay over real pyserial URLs: socket:// to a fake device server, loop://, auto-detect, replug."""
import numpy as np
import pytest

from link_fakes import FakeDevice, FakeServer
from tinygl.display import open_display
from tinygl.display.serial import SerialDisplay, detect
from tinygl.link.errors import LinkError, LinkTimeout


@pytest.fixture
def server():
    s = FakeServer(FakeDevice(width=40, height=24))
    yield s
    s.close()


def test_socket_url_frames_and_context_manager(server):
    rng = np.random.default_rng(0)
    with open_display("serial:" + server.url) as disp:
        assert isinstance(disp, SerialDisplay) and (disp.width, disp.height) == (40, 24)
        fb = np.zeros((24, 40), np.uint16)
        for i in range(3):
            fb[i * 5:i * 5 + 6, 3:30] = rng.integers(0, 65536, (6, 27), dtype=np.uint16)
            st = disp.show(fb)
            assert st["status"] == "match" and st["bytes_sent"] > 0
            with server.lock:
                assert np.array_equal(server.device.panel, fb)
        assert disp.ping() < 1.0
    assert not disp.transport.port.is_open
    with pytest.raises(LinkError, match="closed"):
        disp.show(fb)  # never silently reopens the port


def test_loop_url_echo_is_not_a_device():
    # loop:// echoes our HELLO back: a valid packet, but not an INFO -> a clear timeout
    with pytest.raises(LinkTimeout, match="loop://.*no INFO"):
        SerialDisplay("loop://", ack_timeout=0.05, max_retries=1)


def test_detect_picks_the_answering_port(server):
    assert detect(["loop://", server.url], timeout=0.5) == server.url
    with pytest.raises(LinkError, match="no tinygl device found.*loop://"):
        detect(["loop://"], timeout=0.05)
    with pytest.raises(LinkError, match="no serial ports"):
        detect([])


def test_unplug_and_replug_resumes_with_full_refresh(server):
    disp = SerialDisplay(server.url, ack_timeout=0.5, reconnect_s=5.0)
    fb = np.full((24, 40), 0x1234, np.uint16)
    disp.show(fb)
    server.drop_client()
    with server.lock:
        server.device.boot()         # the board lost power while unplugged
        server.device.outbox = []    # its BOOT INFO went nowhere
    fb[2:5, 2:5] = 0xFFFF
    st = disp.show(fb)
    assert st["full"] and st["status"] == "match"
    with server.lock:
        assert np.array_equal(server.device.panel, fb)
    assert server.connections == 2
    disp.close()


def test_unplug_mid_frame_resumes_with_full_refresh(server):
    rng = np.random.default_rng(4)
    disp = SerialDisplay(server.url, ack_timeout=0.5, reconnect_s=5.0)
    disp.show(np.zeros((24, 40), np.uint16))
    fb = rng.integers(0, 65536, (24, 40), dtype=np.uint16)  # about 8 packets of RAW bands
    with server.lock:
        server.unplug_at = server.received + 700
    st = disp.show(fb)
    assert st["resets"] == 1 and st["full"] and st["status"] == "match"
    with server.lock:
        assert np.array_equal(server.device.panel, fb)
    disp.close()


def test_bad_spec_is_a_clear_error():
    with pytest.raises(ValueError, match="unknown display"):
        open_display("hdmi:0")


@pytest.mark.parametrize("url", ["spy://{tmp}/port?file={tmp}/made", "hwgrep://.*", "alt://{tmp}/x?class=Serial",
                                 "cp2110://0001:0002:00"])
def test_unlisted_url_schemes_are_refused_before_pyserial_sees_them(tmp_path, url):
    """pyserial's spy:// writes any file it is told to; only a device path, socket://,
    rfc2217:// and loop:// are opened unless any_url=True."""
    url = url.format(tmp=tmp_path)
    with pytest.raises(ValueError, match="not allowed"):
        open_display("serial:" + url)
    with pytest.raises(ValueError, match="not allowed"):
        SerialDisplay(url, ack_timeout=0.05, max_retries=0)
    assert not (tmp_path / "made").exists()


def test_any_url_opens_other_handlers_on_request(tmp_path):
    import os

    master, slave = os.openpty()
    try:
        with pytest.raises(LinkTimeout):  # a silent pty, but pyserial's spy:// opened it
            SerialDisplay("spy://%s?file=%s" % (os.ttyname(slave), tmp_path / "log"), ack_timeout=0.05,
                          max_retries=0, any_url=True)
    finally:
        os.close(master)
        os.close(slave)
    assert (tmp_path / "log").exists()
