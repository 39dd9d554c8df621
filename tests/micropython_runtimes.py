"""The two real MicroPythons the firmware tests and bench/fw_decode.py run jobs under.

- ``wasm``: the WebAssembly port (npm, tests/mpwasm/package.json), no native emitter, so the
  firmware's portable loops run;
- ``unix``: the unix port with the native and viper emitters, at the path in the environment
  variable TINYGL_MICROPYTHON (.ci/run sets it), so the viper fast paths are selected and run.

A job is a MicroPython script (tests/mpwasm/job_*.py) run with the firmware and a fake
``machine`` (tests/mpwasm/fake_machine.py) importable and its own directory as the cwd; it
prints one JSON line. Under CI (TINYGL_REQUIRE_REFERENCE=1) a missing runtime is a failure,
elsewhere a skip that names what is missing.
"""
from __future__ import annotations

import fcntl
import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
HARNESS = TESTS / "mpwasm"
FIRMWARE = TESTS.parent / "firmware"
WASM_PACKAGE = HARNESS / "node_modules" / "@micropython" / "micropython-webassembly-pyscript"
ENV_BINARY = "TINYGL_MICROPYTHON"
UNIX_HEAP = "64M"


def missing(reason: str) -> None:
    """Fail under CI (TINYGL_REQUIRE_REFERENCE=1), skip elsewhere."""
    if os.environ.get("TINYGL_REQUIRE_REFERENCE") == "1":
        pytest.fail(reason + " (required: TINYGL_REQUIRE_REFERENCE=1)")
    pytest.skip(reason)


class Runtime:
    """One MicroPython that runs jobs; ``viper`` says whether its native emitter exists."""

    name = ""
    viper = False

    def command(self, jobdir: Path, script: str) -> list[str]:
        raise NotImplementedError

    def run_job(self, tmp_path: Path, job: str, files: dict[str, bytes], timeout: float = 300) -> dict:
        """Run tests/mpwasm/<job> with ``files`` beside it; returns the JSON line it printed."""
        out = self.run_source(tmp_path, (HARNESS / job).read_text(), files, timeout)
        return json.loads(out.strip().splitlines()[-1])

    def run_source(self, tmp_path: Path, source: str, files: dict[str, bytes], timeout: float = 600) -> str:
        """Run the script ``source`` in a fresh job directory under ``tmp_path``; its stdout."""
        jobdir = Path(tempfile.mkdtemp(prefix="job-", dir=tmp_path))
        shutil.copy(HARNESS / "fake_machine.py", jobdir / "machine.py")
        (jobdir / "job.py").write_text(source)
        for name, data in files.items():
            (jobdir / name).write_bytes(data)
        r = subprocess.run(self.command(jobdir, "job.py"), capture_output=True, text=True,
                           timeout=timeout, cwd=jobdir, env=self.env())
        assert r.returncode == 0, f"MicroPython ({self.name}) job failed:\n" + r.stderr + r.stdout
        return r.stdout

    def env(self) -> dict[str, str]:
        return dict(os.environ)


class WasmRuntime(Runtime):
    name = "wasm"

    def __init__(self, node: str) -> None:
        self.node = node

    def command(self, jobdir: Path, script: str) -> list[str]:
        return [self.node, str(HARNESS / "run.mjs"), str(FIRMWARE), str(jobdir), script]


class UnixRuntime(Runtime):
    name = "unix"
    viper = True

    def __init__(self, binary: str) -> None:
        self.binary = binary

    def command(self, jobdir: Path, script: str) -> list[str]:
        return [self.binary, "-X", f"heapsize={UNIX_HEAP}", script]

    def env(self) -> dict[str, str]:
        # sys.path: the script's directory (fake machine.py) first, then the firmware
        return dict(os.environ, MICROPYPATH=str(FIRMWARE))


def wasm_runtime() -> WasmRuntime | None:
    """The WebAssembly port, installed with npm ci on first use; None without node/npm."""
    node_bin, npm_bin = shutil.which("node"), shutil.which("npm")
    if node_bin is None or npm_bin is None:
        return None
    with open(Path(tempfile.gettempdir()) / "tinygl-mpwasm-install.lock", "w") as lock:  # xdist workers install once
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (WASM_PACKAGE / "micropython.mjs").exists():
            r = subprocess.run([npm_bin, "ci", "--no-audit", "--no-fund"], cwd=HARNESS,
                               capture_output=True, text=True, timeout=300)
            assert r.returncode == 0, "npm ci in tests/mpwasm failed:\n" + r.stdout + r.stderr
    return WasmRuntime(node_bin)


def unix_binary() -> str | None:
    """The unix-port binary named by TINYGL_MICROPYTHON, if that file is executable."""
    path = os.environ.get(ENV_BINARY)
    return path if path and os.access(path, os.X_OK) else None


def runtime(name: str) -> Runtime:
    """The named runtime, or a skip (a failure under CI) saying what is missing."""
    if name == "wasm":
        rt = wasm_runtime()
        if rt is None:
            missing("node/npm not installed: the MicroPython WebAssembly port cannot run here")
        return rt
    binary = unix_binary()
    if binary is None:
        missing(f"set {ENV_BINARY} to MicroPython's unix-port binary (with viper) to run the firmware on it"
                f" (now: {os.environ.get(ENV_BINARY)!r})")
    return UnixRuntime(binary)
