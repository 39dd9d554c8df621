"""The viewer window under Xvfb: shows the glass at zoom, mouse = touch, keys = joystick and buttons."""
import os
import shutil
import subprocess
import time
from pathlib import Path

import pytest

from tinygl.firmware import tglwire as w
from tinygl.hostsim.board import SimBoard


@pytest.fixture(scope="module")
def xdisplay():
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (CI installs the xvfb package; apt-get install xvfb)")
    base = 90 + os.getpid() % 100            # parallel test workers pick different displays
    n = next(d for d in range(base, base + 100)
             if not Path(f"/tmp/.X11-unix/X{d}").exists() and not Path(f"/tmp/.X{d}-lock").exists())
    proc = subprocess.Popen(["Xvfb", f":{n}", "-screen", "0", "800x600x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 10
    while not Path(f"/tmp/.X11-unix/X{n}").exists():
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            pytest.skip(f"Xvfb :{n} did not start")
        time.sleep(0.05)
    old = os.environ.get("DISPLAY")
    os.environ["DISPLAY"] = f":{n}"
    yield f":{n}"
    if old is None:
        os.environ.pop("DISPLAY", None)
    else:
        os.environ["DISPLAY"] = old
    proc.terminate()
    proc.wait(5)


def draw_frame(board):
    """HELLO, then two SOLID rectangles: left half red, right half blue (logical 240x320)."""
    board.feed(w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 1)))
    board.feed(w.build_packet(w.RECT, 0, w.pack_rect_header(0, 0, 120, 320, w.ENC_SOLID) + b"\xf8\x00"))
    board.feed(w.build_packet(w.RECT, 1, w.pack_rect_header(120, 0, 120, 320, w.ENC_SOLID) + b"\x00\x1f"))


def test_viewer_shows_glass_and_maps_mouse_and_keys(xdisplay):
    from tinygl.hostsim.viewer import Viewer
    with SimBoard("esp32s3-st7789") as board:
        draw_frame(board)
        v = Viewer(board, zoom=2)
        v.root.update()
        assert (int(v.canvas["width"]), int(v.canvas["height"])) == (480, 640)
        assert v.photo.get(10, 10) == (255, 0, 0) and v.photo.get(470, 630) == (0, 0, 255)
        # Mouse: window pixel (100, 300) at zoom 2 is screen (50, 150), which is glass (50, 150) here.
        v.canvas.event_generate("<ButtonPress-1>", x=100, y=300)
        v.root.update()
        s = board.touch_surface
        assert s.down and (s.x, s.y) == (50, 150)
        v.canvas.event_generate("<B1-Motion>", x=140, y=300)
        v.root.update()
        assert (s.x, s.y) == (70, 150)
        v.canvas.event_generate("<ButtonRelease-1>", x=140, y=300)
        v.root.update()
        assert not s.down
        # Keys: arrows deflect the stick, "a" presses button A.
        v.canvas.focus_force()
        v.canvas.event_generate("<KeyPress>", keysym="Right")
        v.root.update()
        assert (board.joystick.x, board.joystick.y) == (1, 0)
        v.canvas.event_generate("<KeyRelease>", keysym="Right")
        v.canvas.event_generate("<KeyPress>", keysym="a")
        v.root.update()
        assert board.joystick.x == 0
        board.run_for(20)
        assert board.buttons["A"].closed and board.hw.nets[board.config["buttons"]["A"]].level() == 0
        v.root.destroy()


def test_viewer_dims_with_backlight(xdisplay):
    from tinygl.hostsim.viewer import Viewer
    with SimBoard("esp32s3-st7789") as board:
        draw_frame(board)
        board.feed(w.build_packet(w.BACKLIGHT, 2, bytes([64])))
        v = Viewer(board, zoom=1)
        v.root.update()
        r = v.photo.get(5, 5)[0]
        assert abs(r - 255 * 64 * 257 // 65535) <= 2
        v.root.destroy()
