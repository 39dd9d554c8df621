"""A control socket into a running ``python -m tinygl.hostsim``: a client sends hostsim.script JSON
lines (taps, drags, buttons, stick) and each is scheduled on the served board as it arrives, with
``t`` counted from its arrival; every line is answered with ``{"ok": true, "done_ms": ...}`` or
``{"ok": false, "error": ...}``. Also ``{"glass": true}`` answers with the glass's CRC-32, so a
test can wait for what the panel shows.
"""
from __future__ import annotations

import json
import socket
import threading

from tinygl.hostsim import script
from tinygl.hostsim.board import SimBoard
from tinygl.hostsim.link import _parse_socket_url


class ControlServer:
    """Accepts clients on ``socket://host:port`` (port 0 picks one; ``url`` says which) in a thread."""

    def __init__(self, board: SimBoard, listen: str) -> None:
        self.board = board
        host, port = _parse_socket_url(listen)
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._sock.bind((host, port))
        self._sock.listen(4)
        self._sock.settimeout(0.2)
        self.url = f"socket://{host}:{self._sock.getsockname()[1]}"
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._serve, name="hostsim-control", daemon=True)

    def start(self) -> "ControlServer":
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=5)
        self._sock.close()

    def answer(self, line: str) -> dict:
        """The reply to one line (also usable without a socket)."""
        try:
            request = json.loads(line)
            if isinstance(request, dict) and request.get("glass"):
                with self.board.lock:
                    return {"ok": True, "crc32": self.board.crc32(), "now_ms": self.board.clock.now_us / 1000}
            done = script.schedule(self.board, script.parse([line]))
            return {"ok": True, "done_ms": done / 1000}
        except (ValueError, TypeError) as e:
            return {"ok": False, "error": str(e)}

    def _serve(self) -> None:
        while not self._stop.is_set():
            try:
                conn, _ = self._sock.accept()
            except (socket.timeout, OSError):
                continue
            threading.Thread(target=self._client, args=(conn,), daemon=True).start()

    def _client(self, conn: socket.socket) -> None:
        with conn, conn.makefile("rw", encoding="utf-8", newline="\n") as f:
            for line in f:
                if self._stop.is_set():
                    return
                if line.strip():
                    f.write(json.dumps(self.answer(line)) + "\n")
                    f.flush()


def start_inputs(board: SimBoard, server, input_file: str | None, control_url: str | None) -> list:
    """``--input`` (a gesture file played once a client is connected to ``server``) and ``--control``
    (a ControlServer); returns the functions that stop them."""
    stops = []
    if input_file:
        with open(input_file) as f:
            actions = script.parse(f)
        done = threading.Event()

        def play() -> None:
            while not done.wait(0.01):
                if server.connected:
                    script.schedule(board, actions)
                    return
        threading.Thread(target=play, name="hostsim-input", daemon=True).start()
        stops.append(done.set)
    if control_url:
        control = ControlServer(board, control_url).start()
        print(f"hostsim: control on {control.url}", flush=True)
        stops.append(control.stop)
    return stops
