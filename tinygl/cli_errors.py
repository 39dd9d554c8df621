"""The command line's answer to a user's mistake: one line saying what went wrong and a hint, not a traceback.

``explain(exc)`` returns (message, hint) for the errors a user causes (a port with nothing on it,
a device that does not answer, a bad --display string, a missing example or optional package),
or None for anything else, which stays a traceback because it is a bug.
"""
from __future__ import annotations

DISPLAY_HINT = ("--display takes sim[:BOARD], serial:PORT_OR_URL, spi:BUS.DEV?dc=..&rst=..&panel=.. "
                "or png:DIR")
HOSTSIM_HINT = ("nothing is listening there; a simulated board serves one with "
                "`python -m tinygl.hostsim --listen socket://127.0.0.1:7777 --headless`")
PORT_HINT = "check the port name; `tinygl devices` lists the boards that answer"
FIRMWARE_HINT = ("the port opened but no tinygl firmware answered; `tinygl flash --board BOARD --port PORT` "
                 "installs it")


def explain(exc: BaseException) -> tuple[str, str] | None:
    """(one-line message, hint) for a user error, None for an unexpected exception."""
    import serial

    from tinygl.link.errors import LinkError
    from tinygl.rawrepl import ReplError

    text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    if isinstance(exc, (serial.SerialException, ConnectionRefusedError, ConnectionResetError)):
        refused = "refused" in text.lower() or isinstance(exc, ConnectionRefusedError)
        return text, HOSTSIM_HINT if refused else PORT_HINT
    if isinstance(exc, LinkError):
        return text, FIRMWARE_HINT
    if isinstance(exc, ReplError):
        return text, "a MicroPython board shows a >>> prompt on that port in a serial terminal"
    if isinstance(exc, ModuleNotFoundError):
        return text, "install the optional dependency the message names"
    if isinstance(exc, FileNotFoundError) and "example" in text:
        return text, "`tinygl list` names the examples; a path to a .py file works too"
    if isinstance(exc, (ValueError, FileNotFoundError, PermissionError)):
        return text, DISPLAY_HINT if "display" in text or "spi" in text else "see `tinygl --help`"
    return None
