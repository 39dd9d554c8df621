"""Scripted fingers into a served board: a gesture file and a control socket of python -m tinygl.hostsim,
driving an example that talks to the server over a real TCP socket."""
import json
import re
import socket
import subprocess
import sys
import time
import types

import pytest

import tinygl
from tinygl.app import load_example
from tinygl.display import open_display
from tinygl.hostsim.board import SimBoard
from tinygl.hostsim.control import ControlServer
from tinygl.hostsim.script import ScriptError, parse, schedule


def test_script_parse_and_errors():
    acts = parse(['# a comment', '', '{"t": 10, "tap": [1, 2]}', '{"button": "A", "hold": 50}'])
    assert [a["line"] for a in acts] == [3, 4]
    with pytest.raises(ScriptError, match="line 1: not JSON"):
        parse(["{tap"])
    with pytest.raises(ScriptError, match="line 1: want one of"):
        parse(['{"tap": [1, 2], "drag": [1, 2, 3, 4]}'])
    with SimBoard("pico-ili9341") as b:
        with pytest.raises(ScriptError, match="no button 'A'"):
            schedule(b, parse(['{"button": "A"}']))
        with pytest.raises(ScriptError, match="no joystick"):
            schedule(b, parse(['{"stick": [1, 0]}']))
        with pytest.raises(ScriptError, match="tap wants 2 numbers"):
            schedule(b, parse(['{"tap": [1]}']))


def test_control_answers_and_schedules_on_the_board_clock():
    with SimBoard("pico-st7789") as b:
        c = ControlServer(b, "socket://127.0.0.1:0")
        try:
            reply = c.answer('{"t": 100, "tap": [10, 20], "hold": 50}')
            assert reply["ok"] and reply["done_ms"] == pytest.approx(b.clock.now_us / 1000 + 150)
            assert c.answer('{"frobnicate": 1}')["ok"] is False
            b.run_for(120)
            assert b.touch_surface.down and (b.touch_surface.x, b.touch_surface.y) == (10, 20)
            assert c.answer('{"glass": true}')["crc32"] == b.crc32()
        finally:
            c.stop()


def test_served_board_driven_by_a_gesture_file_and_the_control_socket(tmp_path):
    taps = tmp_path / "taps.jsonl"
    taps.write_text('{"t": 300, "tap": [40, 40]}\n{"t": 600, "tap": [200, 200]}\n')
    proc = subprocess.Popen([sys.executable, "-m", "tinygl.hostsim", "--board", "pico-st7789", "--headless",
                             "--listen", "socket://127.0.0.1:0", "--control", "socket://127.0.0.1:0",
                             "--input", str(taps)], stdout=subprocess.PIPE, text=True)
    try:
        urls = {}
        while len(urls) < 2:
            line = proc.stdout.readline()
            assert line, "hostsim exited"
            m = re.search(r"(control|listening) on (socket://\S+)", line)
            if m:
                urls[m.group(1)] = m.group(2)
        host, port = urls["control"][len("socket://"):].rsplit(":", 1)
        example = load_example("square")
        with open_display("serial:" + urls["listening"]) as d, socket.create_connection((host, int(port))) as ctl:
            f = ctl.makefile("rw", encoding="utf-8", newline="\n")
            f.write('{"t": 900, "tap": [120, 60]}\n')
            f.flush()
            assert json.loads(f.readline())["ok"]
            last, opened = {}, {}

            def start(window):
                opened["window"] = window
                return example.start(window)

            # until all three taps are in, however slowly a loaded machine turns the loop; 20 s bounds a lost tap
            window = tinygl.run(types.SimpleNamespace(start=start), d, seconds=20.0,
                                until=lambda: opened["window"].state.index >= 3 * 6,
                                on_present=lambda fb, n: last.update(fb=fb.copy()))
            assert window.state.index == 3 * 6                   # two taps from the file, one from the socket
            f.write('{"glass": true}\n')
            f.flush()
            assert json.loads(f.readline())["crc32"] == tinygl.frame_crc32(last["fb"])
    finally:
        proc.terminate()
        proc.wait(10)
