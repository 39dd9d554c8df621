"""SerialDisplay: a tinygl device on a serial port or pyserial URL (/dev/ttyACM0, COM3, socket://,
rfc2217://, loop://).

``SerialTransport`` wraps a pyserial port into the link's Transport interface. If the port
vanishes (unplugged) it is reopened for up to ``reconnect_s``; a reopened port counts as a device
reset, so the session re-handshakes and the next frame is sent in full. Only a device path and
the URL schemes of SAFE_SCHEMES are opened: pyserial's other handlers read or write local files
(``spy://...?file=``) or scan ports (``hwgrep://``), so they need ``any_url=True``.
"""
from __future__ import annotations

import time

import serial
import serial.tools.list_ports

from tinygl.display.base import LinkDisplay
from tinygl.link.errors import DeviceReset, LinkError
from tinygl.link.session import Session

DEFAULT_BAUD = 921600  # ignored by USB CDC ports and sockets; used by real UARTs
SAFE_SCHEMES = ("socket", "rfc2217", "loop")  # pyserial URL handlers that touch no local file


def check_url(url: str, any_url: bool = False) -> str:
    """``url`` if it is a device path or a SAFE_SCHEMES URL (or ``any_url``); ValueError otherwise."""
    if not isinstance(url, str) or not url:
        raise ValueError("serial port must be a device path or URL, got %r" % (url,))
    scheme, sep, _ = url.partition("://")
    if sep and not any_url and scheme.lower() not in SAFE_SCHEMES:
        raise ValueError("serial URL scheme %r is not allowed (allowed: a device path, %s); pass "
                         "any_url=True to use other pyserial handlers"
                         % (scheme, ", ".join(s + "://" for s in SAFE_SCHEMES)))
    return url


class SerialTransport:
    """Transport over pyserial's serial_for_url (wall-clock time)."""

    def __init__(self, url: str, baudrate: int = DEFAULT_BAUD, reconnect_s: float = 5.0,
                 any_url: bool = False) -> None:
        self.url = check_url(url, any_url)
        self.baudrate = baudrate
        self.reconnect_s = reconnect_s
        self.port = serial.serial_for_url(url, baudrate=baudrate, timeout=0.0, write_timeout=5.0)
        self._timeout = 0.0

    def _lost(self, err: Exception) -> None:
        """The port failed: reopen it (a fresh device as far as the protocol goes) or give up."""
        try:
            self.port.close()
        except (OSError, serial.SerialException):
            pass
        deadline = time.monotonic() + self.reconnect_s
        while True:
            try:
                self.port = serial.serial_for_url(self.url, baudrate=self.baudrate, timeout=0.0,
                                                  write_timeout=5.0)
                break
            except (OSError, serial.SerialException):
                if time.monotonic() >= deadline:
                    raise LinkError("%s: port lost (%s) and not back within %.1f s"
                                    % (self.url, err, self.reconnect_s)) from err
                time.sleep(0.1)
        self._timeout = 0.0
        raise DeviceReset("%s: port reopened after %s" % (self.url, err))

    def _set_timeout(self, timeout: float) -> None:
        if timeout != self._timeout:
            self.port.timeout = self._timeout = timeout

    def write(self, data: bytes) -> None:
        try:
            self.port.write(data)
        except (OSError, serial.SerialException) as e:
            self._lost(e)

    def read(self, max_bytes: int, timeout: float) -> bytes:
        try:
            self._set_timeout(timeout)
            first = self.port.read(1)
            if not first or max_bytes <= 1:
                return first
            self._set_timeout(0.0)  # then whatever else has arrived, without waiting
            return first + self.port.read(max_bytes - 1)
        except (OSError, serial.SerialException) as e:
            self._lost(e)

    def clock(self) -> float:
        return time.monotonic()

    def close(self) -> None:
        self.port.close()


def candidate_ports() -> list[str]:
    """Serial ports that may hold a tinygl device, USB ones first."""
    ports = sorted(serial.tools.list_ports.comports(), key=lambda p: (p.vid is None, p.device))
    return [p.device for p in ports]


def detect(candidates: list[str] | None = None, baudrate: int = DEFAULT_BAUD, timeout: float = 0.3) -> str:
    """The first port answering HELLO with an INFO; LinkError listing what was tried otherwise."""
    tried = []
    for url in candidate_ports() if candidates is None else candidates:
        try:
            transport = SerialTransport(url, baudrate, reconnect_s=0.0)
        except (OSError, serial.SerialException) as e:
            tried.append("%s (%s)" % (url, e))
            continue
        try:
            Session(transport, url, ack_timeout=timeout, max_retries=1).handshake()
            return url
        except LinkError as e:
            tried.append("%s (%s)" % (url, type(e).__name__))
        finally:
            transport.close()
    raise LinkError("no tinygl device found; tried: %s" % (", ".join(tried) or "no serial ports"))


class SerialDisplay(LinkDisplay):
    """A tinygl device over a pyserial URL; ``url=None`` auto-detects it among the serial ports."""

    def __init__(self, url: str | None = None, *, baudrate: int = DEFAULT_BAUD, ack_timeout: float = 0.5,
                 max_retries: int = 6, budget_bytes: int | None = None, reconnect_s: float = 5.0,
                 tile: tuple[int, int] = (16, 8), target_fps: float | None = None,
                 any_url: bool = False) -> None:
        self.url = url or detect(baudrate=baudrate)
        super().__init__(SerialTransport(self.url, baudrate, reconnect_s, any_url), self.url, ack_timeout,
                         max_retries, budget_bytes, tile, target_fps)
