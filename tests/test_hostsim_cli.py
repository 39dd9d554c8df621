"""python -m tinygl.hostsim over a real socket and a pty, opened with pyserial as real hardware would be."""
import json
import os
import re
import select
import subprocess
import sys
import time
import zlib

import numpy as np
import pytest
import serial

from tinygl.firmware import tglwire as w
from tinygl.gl.framebuffer import frame_crc32


def start(args, tmp_path):
    proc = subprocess.Popen([sys.executable, "-m", "tinygl.hostsim", "--headless", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    ready, _, _ = select.select([proc.stdout], [], [], 20)
    if not ready:
        proc.kill()
        pytest.fail("hostsim did not announce itself within 20 s")
    line = proc.stdout.readline()
    m = re.search(r"listening on (\S+)", line)
    assert m, line + proc.stderr.read()
    return proc, m.group(1)


def stop(proc):
    proc.terminate()
    try:
        assert proc.wait(10) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
    return proc.stdout.read()


def packets_until(port, parser, want, seconds=10):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        for ptype, _f, _s, payload in parser.packets(port.read(256)):
            if want(ptype, payload):
                return bytes(payload)
    pytest.fail("no matching packet within %s s" % seconds)


def hello(port, parser, session):
    port.write(w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, session)))
    p = packets_until(port, parser, lambda t, p: t == w.INFO and w.unpack_info(p)["session"] == session)
    return w.unpack_info(p)


def test_socket_hello_info_and_capture(tmp_path):
    cap = tmp_path / "cap"
    proc, url = start(["--board", "pico-st7789", "--listen", "socket://127.0.0.1:0", "--capture", str(cap)], tmp_path)
    try:
        assert url.startswith("socket://127.0.0.1:")
        port = serial.serial_for_url(url, timeout=0.02)
        parser = w.Parser(w.UPSTREAM_MAX_PAYLOAD)
        info = hello(port, parser, 0xC0FFEE)
        assert (info["width"], info["height"], info["panel"]) == (240, 240, "st7789")
        frame = np.zeros((240, 240), dtype=np.uint16)
        frame[:, :120] = 0xF800
        frame[100:140, :] = 0x07E0
        be = frame.astype(">u2").tobytes()
        seq = 0
        for y in range(0, 240, 4):                       # bands of 4 rows fit max_payload
            port.write(w.build_packet(w.RECT, seq, w.pack_rect_header(0, y, 240, 4, w.ENC_RAW)
                                      + be[y * 480:(y + 4) * 480]))
            seq += 1
            if seq % 4 == 0:                             # stay inside the device's window of 4
                packets_until(port, parser, lambda t, p: t == w.ACK and w.unpack_ack(p)[0] == seq)
        port.write(w.build_packet(w.FRAME_END, seq, w.pack_frame_end(9, zlib.crc32(be))))
        done = w.unpack_frame_done(packets_until(port, parser, lambda t, p: t == w.FRAME_DONE))
        assert done[0] == 9 and done[2] == w.DONE_MATCH
        port.close()
    finally:
        out = stop(proc)
    assert "captured 1 frames" in out
    lines = [json.loads(s) for s in (cap / "frames.jsonl").read_text().splitlines()]
    assert lines == [{"frame": 9, "crc32": frame_crc32(frame)}]
    assert (cap / "frame_000009.png").is_file()


def test_pty_hello_info(tmp_path):
    proc, path = start(["--board", "pico-ili9341", "--pty"], tmp_path)
    try:
        port = serial.Serial(path, timeout=0.02)
        info = hello(port, w.Parser(w.UPSTREAM_MAX_PAYLOAD), 5)
        assert (info["width"], info["height"], info["board"]) == (320, 240, "pico-ili9341")
        assert info["inputs"] & w.INPUT_TOUCH
        port.close()
    finally:
        stop(proc)


def test_viewer_without_a_display_says_so(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    r = subprocess.run([sys.executable, "-m", "tinygl.hostsim", "--listen", "socket://127.0.0.1:0"], capture_output=True,
                       text=True, timeout=30, cwd=tmp_path, env=env)
    assert r.returncode == 2 and "--headless" in r.stderr


def test_bad_arguments_exit_with_a_message(tmp_path):
    r = subprocess.run([sys.executable, "-m", "tinygl.hostsim", "--board", "nope", "--listen", "socket://127.0.0.1:0",
                        "--headless"], capture_output=True, text=True, timeout=30, cwd=tmp_path)
    assert r.returncode == 2 and "unknown board 'nope'" in r.stderr


def test_in_process_capture_and_gif(tmp_path):
    from PIL import Image

    from tinygl.hostsim.board import SimBoard
    from tinygl.hostsim.capture import FrameCapture, GifRecorder

    with SimBoard("pico-st7789") as board:
        cap = FrameCapture(board, tmp_path / "c")
        gif = GifRecorder(board)
        board.feed(w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 1)))
        frames = []
        for n, colour in enumerate((0xF800, 0x07E0, 0x001F)):
            fb = np.full((240, 240), colour, dtype=np.uint16)
            board.feed(w.build_packet(w.RECT, 2 * n, w.pack_rect_header(0, 0, 240, 240, w.ENC_SOLID)
                                      + colour.to_bytes(2, "big")))
            board.feed(w.build_packet(w.FRAME_END, 2 * n + 1, w.pack_frame_end(n, zlib.crc32(fb.astype(">u2").tobytes()))))
            board.run_for(50)
            frames.append(fb)
        lines = [json.loads(s) for s in (tmp_path / "c" / "frames.jsonl").read_text().splitlines()]
        assert lines == [{"frame": n, "crc32": frame_crc32(fb)} for n, fb in enumerate(frames)]
        png = Image.open(tmp_path / "c" / "frame_000001.png")
        assert png.size == (240, 240) and png.getpixel((0, 0)) == (0, 255, 0)
        assert gif.save(tmp_path / "a.gif")
        g = Image.open(tmp_path / "a.gif")
        assert g.n_frames == 3
