"""Shared test configuration: make tests/ importable (golden.py, reference/) and keep hypothesis quick."""
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

sys.path.insert(0, str(Path(__file__).parent))

settings.register_profile("tinygl", max_examples=50, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("tinygl")


@pytest.fixture(autouse=True)
def strict_panels(monkeypatch):
    """The project's drivers honour every datasheet wait: simulated panels drop early commands here
    (tests of the lenient default ask for strict=False explicitly)."""
    from tinygl.hostsim import panels
    monkeypatch.setattr(panels, "STRICT_DEFAULT", True)


# Test files that compile the same fused programs (the compiled conformance scenes and their batch twins):
# one xdist group, so one worker compiles each program and the other loads it from the cache.
SHARED_PROGRAMS = {"test_conformance.py": "compiled-scenes", "test_fused.py": "compiled-scenes"}
# The groups that take longest on a cold numba cache, handed out in this order (pytest runs with
# --no-loadscope-reorder; xdist gives the first group to the first worker, the second to the second, and each
# later one to the worker that finishes first), so that no long group is left to the end and the two workers do
# not compile the same shared kernels at once (the cache lock serialises saves, not compiles): the compiled scenes
# compile the rasterizer's shared kernels (fused_raster, raster, clip, ops) while test_session compiles the link
# encoder's; the textured programs then find the first set cached and the emulated Pico the second.
SLOW_GROUPS_FIRST = ("compiled-scenes", "test_session.py", "test_conformance_compiled_textures.py",
                     "test_emupico.py", "test_firmware_micropython.py", "test_e2e_faults.py", "test_flash.py",
                     "test_algorithms.py", "test_tdelta.py", "test_hdelta.py", "test_delta.py", "test_examples.py",
                     "test_firmware_device.py")


def pytest_collection_modifyitems(config, items) -> None:
    """Group tests by file for xdist's loadgroup (as loadfile would), files in SHARED_PROGRAMS together: the two
    workers never compile the same numba kernels at once on a cold cache; the SLOW_GROUPS_FIRST come first."""
    rank = {group: i for i, group in enumerate(SLOW_GROUPS_FIRST)}
    keyed = []
    for index, item in enumerate(items):
        name = item.path.name
        group = SHARED_PROGRAMS.get(name, name)
        item.add_marker(pytest.mark.xdist_group(group))
        keyed.append((rank.get(group, len(rank)), index, item))
    items[:] = [item for _, _, item in sorted(keyed, key=lambda k: k[:2])]


def pytest_report_header(config) -> str:
    """Name the Mesa llvmpipe the conformance tests compare against (or why there is none)."""
    from reference import llvmpipe

    return f"reference: {llvmpipe.version()} (TINYGL_REQUIRE_REFERENCE={llvmpipe.os.environ.get(llvmpipe.REQUIRE_ENV, '0')})"


@pytest.fixture(scope="session")
def xdisplay():
    """One Xvfb per test process: Tk keeps its X connection after a window is destroyed, and a
    second server started after the first one died made the next Tk window exit the process."""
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
