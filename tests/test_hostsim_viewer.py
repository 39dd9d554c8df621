"""The viewer window under Xvfb: shows the glass at zoom, mouse = touch, keys = joystick and buttons."""

import pytest

from tinygl.firmware import tglwire as w
from tinygl.hostsim.board import SimBoard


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
