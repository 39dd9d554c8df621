"""The command line: one line and a hint for a user's mistakes (exit 2), --debug for the traceback,
whole descriptions in `tinygl list`, and the first-run compile notice."""
import io
import re
import socket
from pathlib import Path

import numba
import pytest

from tinygl.__main__ import main, summary
from tinygl.compile_notice import compile_notice


def free_port() -> int:
    """A localhost port with nothing listening on it (bound, then released)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("argv,needle,hint", [
    (["run", "cube", "--display", "bogus"], "unknown display 'bogus'", "--display takes sim[:BOARD]"),
    (["run", "no_such_example"], "no example 'no_such_example'", "`tinygl list` names the examples"),
    (["run", "cube", "--display", "serial:/dev/tinygl-no-such-port"], "could not open port", "check the port"),
])
def test_user_errors_print_one_line_and_a_hint(argv, needle, hint, capsys):
    assert main(argv) == 2
    # without the compile notice a first run on a cold numba cache prints before the error
    err = [line for line in capsys.readouterr().err.splitlines()
           if not re.match(r"tinygl: compil|\s+\[\d+\] ", line)]
    assert len(err) == 2 and err[0].startswith("tinygl: ") and needle in err[0]
    assert err[1].strip().startswith("hint: ") and hint in err[1] and "--debug" in err[1]
    assert "Traceback" not in "\n".join(err)


def test_nothing_listening_on_a_socket_points_at_hostsim(capsys):
    assert main(["run", "cube", "--display", f"serial:socket://127.0.0.1:{free_port()}"]) == 2
    err = capsys.readouterr().err
    assert "refused" in err.lower() and "python -m tinygl.hostsim --listen" in err


def test_a_silent_device_says_to_flash_the_firmware(capsys):
    # a socket that accepts but never answers: the handshake times out
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen(1)
        port = server.getsockname()[1]
        assert main(["run", "cube", "--display", f"serial:socket://127.0.0.1:{port}"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("tinygl: ") and "tinygl flash --board" in err


def test_debug_shows_the_traceback():
    with pytest.raises(ValueError, match="unknown display"):
        main(["run", "cube", "--display", "bogus", "--debug"])


def test_list_prints_whole_first_paragraphs(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    text = " ".join(out.split())
    # ortho_viewer's first paragraph is three source lines: all of it, up to its last sentence
    assert "the book's far = 1 clips the back half of the cube away)." in text
    entries = [e for e in out.split("\n") if e and not e.startswith(" ")]
    examples = [p for p in (Path(__file__).parents[1] / "examples").glob("*.py") if not p.name.startswith("_")]
    assert len(entries) == len(examples) and all(not e.startswith("_") for e in entries)
    assert summary("a b\n  c.\n\nsecond") == "a b c."


def probe_kernel(module: str):
    """A fresh (uncached) numba kernel that claims to live in ``module``."""
    namespace = {"__name__": module}
    exec("def probe(x):\n    return x + 1\n", namespace)
    return numba.njit(namespace["probe"])


def test_compile_notice_speaks_only_for_tinygl_kernels_being_compiled():
    out = io.StringIO()
    with compile_notice(out):
        probe_kernel("tinygl.probe_module")(1)
        probe_kernel("somebody_else")(1)
    text = out.getvalue()
    assert text.startswith("tinygl: compiling the rasterizer once, about ")
    assert "[1] probe_module.probe" in text and "somebody_else" not in text
    assert "compiled 1 kernels in" in text
    quiet = io.StringIO()
    with compile_notice(quiet):
        probe_kernel("somebody_else")(1)
    assert quiet.getvalue() == ""
