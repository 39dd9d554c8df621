"""Link benchmark: bytes per frame of the delta encoder vs full frames and a luma-style grid diff.

Renders the reference animations at 240x240 (tinygl for the cubes, the gasket and the sphere;
a small numpy drawing of its own for the UI, which needs text), encodes each with
tinygl.link.encoder exactly as a display would, and prints one JSON line per animation and link
rate. Byte counts are deterministic; encode_ms is wall-clock time on this machine.

- bytes_per_frame: wire bytes of our RECT packets + FRAME_END (all framing included), mean over
  the frames after the first (the first frame is a full refresh for every method).
- full_bytes: a full raw frame's pixel bytes (115200), no framing.
- grid_bytes: luma.core's ``diff_to_previous(num_segments=16)``: the image cut into a 4x4 grid,
  each changed segment's difference bounding box sent raw; pixel bytes only, no framing.
- fps: 1 / (bytes_per_frame / link_bps + TURNAROUND_S): the modelled link at that rate plus
  the per-frame wait for FRAME_DONE.
- lag_frames: with a per-frame byte budget of link_bps / BUDGET_FPS (graceful degradation), the
  most frames any change waited before it reached the panel; 0 = every frame went out whole.
- sim_fps: frames per second actually reached through hostsim (SimDisplay: the pico-st7789
  firmware behind a SimLink of that rate with 1 ms latency), in simulated time; below ``fps``
  when many small packets make the 4-packet window and the round trip the limit.
- encode_ms (wall clock) and encode_cpu_ms (this thread's CPU time, which a loaded machine
  inflates less) per frame: Encoder.encode plus packing the bands into packets; with
  loadavg_1min, since other work on the machine shows in both, and raw_copy_cpu_ms_min, the
  least CPU time of a frame's big-endian copy in the same run (a reference).
- protocol: 1 (a RECT packet per band) or 2 (RECTS packets holding many bands); rects and
  packets are the means per frame.
- encodings: the RECT encodings the encoder used (DELTA only when the encoder is given a device
  mask with tglwire.ENCMASK_DELTA, as the firmware announces; TDELTA, over the device's shadow
  frame, only in protocol 2 with ENCMASK_TDELTA, which the firmware announces with a shadow;
  HDELTA with ENCMASK_HDELTA, which the firmware decodes but does not announce yet, so sim_fps
  runs without it).
- ``*_nodither`` cases: the same animation with gl.disable(gl.DITHER) (the book's programs run
  with GL's default, dithering on, which turns smooth shading into pixel noise RLE cannot pack).

    .venv/bin/python bench/link.py            # all cases
    .venv/bin/python bench/link.py --frames 10
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from time import perf_counter, thread_time

import numpy as np

import tinygl
from tinygl.firmware import tglwire
from tinygl import app, mv
from tinygl.link.encoder import Encoder
from tinygl.models import color_cube, sphere
from tinygl.shaders import book

SIZE = 240
LINKS = (92_000, 180_000, 1_000_000)  # UART 921600, MicroPython USB CDC, USB full speed (bytes/s)
TURNAROUND_S = 0.002                  # FRAME_END -> FRAME_DONE round trip per frame
GRID = 4                              # luma.core diff_to_previous(num_segments=GRID**2)
FRAME_END_BYTES = tglwire.OVERHEAD + 8
BUDGET_FPS = 10                       # target frame rate for the byte-budget (lag) measurement
# what firmware/device.py announces in INFO with a shadow frame (the encoder uses TDELTA in v2 only),
# plus HDELTA, which it decodes but does not announce yet
DEVICE_ENCODINGS = (tglwire.ENCMASK_RAW | tglwire.ENCMASK_RLE | tglwire.ENCMASK_SOLID | tglwire.ENCMASK_DELTA
                    | tglwire.ENCMASK_TDELTA | tglwire.ENCMASK_HDELTA)
ENC_NAMES = {tglwire.ENC_RAW: "RAW", tglwire.ENC_RLE: "RLE", tglwire.ENC_SOLID: "SOLID",
             tglwire.ENC_DELTA: "DELTA", tglwire.ENC_TDELTA: "TDELTA", tglwire.ENC_HDELTA: "HDELTA"}


# ---- the animations ----------------------------------------------------------------------------
def context(dither: bool):
    gl = tinygl.create_context(SIZE, SIZE)
    if not dither:
        gl.disable(gl.DITHER)
    return gl


def cube_frames(n: int, flat: bool, dither: bool = True) -> list[np.ndarray]:
    """The book's colour cube (examples/cube.py's shaders and spin) turning about x."""
    cube = app.load_example("cube")
    gl = context(dither)
    gl.viewport(0, 0, SIZE, SIZE)
    gl.clearColor(1.0, 1.0, 1.0, 1.0)
    gl.enable(gl.DEPTH_TEST)
    program = tinygl.create_program(gl, cube.vshader, cube.fshader)
    gl.useProgram(program)
    points, colors = color_cube(face_colors=flat)
    app.attribute(gl, program, "vColor", colors, 4)
    app.attribute(gl, program, "vPosition", points, 4)
    loc = gl.getUniformLocation(program, "theta")
    out = []
    for k in range(n):
        gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
        tx, ty, tz = cube.INITIAL_THETA
        gl.uniform3fv(loc, np.array([tx + cube.DEGREES_PER_FRAME * k, ty, tz]))
        gl.drawArrays(gl.TRIANGLES, 0, len(points))
        out.append(tinygl.framebuffer(gl).copy())
    return out


def gasket_frames(n: int) -> list[np.ndarray]:
    """examples/gasket1 (5000 chaos-game points) drawn progressively: 5000/n more points a frame."""
    gasket = app.load_example("gasket1")
    gl = tinygl.create_context(SIZE, SIZE)
    scene = gasket.init(gl)
    out = []
    for k in range(n):
        gl.clear(gl.COLOR_BUFFER_BIT)
        gl.drawArrays(gl.POINTS, 0, scene["count"] * (k + 1) // n)
        out.append(tinygl.framebuffer(gl).copy())
    return out


def sphere_frames(n: int, dither: bool = True) -> list[np.ndarray]:
    """The book's shaded sphere (6.8-6.9: tetrahedron subdivided 4 times, Gouraud Blinn-Phong) turning about y."""
    gl = context(dither)
    gl.viewport(0, 0, SIZE, SIZE)
    gl.clearColor(0.0, 0.0, 0.0, 1.0)
    gl.enable(gl.DEPTH_TEST)
    program = tinygl.create_program(gl, *book.gouraud_blinn_phong)
    gl.useProgram(program)
    points = sphere(4)
    normals = points.copy()
    normals[:, 3] = 0.0
    app.attribute(gl, program, "vPosition", points, 4)
    app.attribute(gl, program, "vNormal", normals, 4)
    light = mv.vec4(1.0, 1.0, 1.0, 0.0)
    ambient, diffuse, specular = mv.vec4(0.2, 0.2, 0.2, 1), mv.vec4(1.0, 0.8, 0.0, 1), mv.vec4(1, 1, 1, 1)
    for name, value in (("ambientProduct", mv.mult(ambient, mv.vec4(1.0, 0.0, 1.0, 1.0))),
                        ("diffuseProduct", mv.mult(diffuse, mv.vec4(1.0, 0.8, 0.0, 1.0))),
                        ("specularProduct", mv.mult(specular, mv.vec4(1.0, 1.0, 1.0, 1.0))),
                        ("lightPosition", light)):
        gl.uniform4fv(gl.getUniformLocation(program, name), mv.flatten(value))
    gl.uniform1f(gl.getUniformLocation(program, "shininess"), 20.0)
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "projectionMatrix"), False,
                        mv.flatten(mv.ortho(-1.2, 1.2, -1.2, 1.2, -2.0, 2.0)))
    mv_loc = gl.getUniformLocation(program, "modelViewMatrix")
    nm_loc = gl.getUniformLocation(program, "normalMatrix")
    out = []
    for k in range(n):
        gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
        model_view = mv.mult(mv.rotateX(20.0), mv.rotateY(3.0 * k))
        gl.uniformMatrix4fv(mv_loc, False, mv.flatten(model_view))
        gl.uniformMatrix3fv(nm_loc, False, mv.flatten(mv.normalMatrix(model_view, True)))
        gl.drawArrays(gl.TRIANGLES, 0, len(points))
        out.append(tinygl.framebuffer(gl).copy())
    return out


# a 3x5 bitmap font, enough for the UI's labels and readout (rows top to bottom, 3 bits each)
FONT = {
    "0": "111101101101111", "1": "010110010010111", "2": "111001111100111", "3": "111001111001111",
    "4": "101101111001001", "5": "111100111001111", "6": "111100111101111", "7": "111001001001001",
    "8": "111101111101111", "9": "111101111001111", "%": "101001010100101", " ": "000000000000000",
    "A": "010101111101101", "B": "110101110101110", "E": "111100110100111", "G": "111100101101111",
    "H": "101101111101101", "I": "111010010010111", "L": "100100100100111", "M": "101111111101101",
    "N": "110101101101101", "O": "111101101101111", "R": "110101110101101", "S": "111100111001111",
    "T": "111010010010010", "U": "101101101101111", "V": "101101101101010", "K": "101110100110101",
    "C": "111100100100111", "D": "110101101101110", "P": "111101111100100",
}


def text(fb: np.ndarray, x: int, y: int, s: str, color: int, scale: int = 2) -> None:
    for i, ch in enumerate(s):
        glyph = np.array([int(b) for b in FONT[ch]], bool).reshape(5, 3)
        big = np.kron(glyph, np.ones((scale, scale), bool))
        cx = x + i * 4 * scale
        fb[y:y + big.shape[0], cx:cx + big.shape[1]][big] = color


def ui_frames(n: int) -> list[np.ndarray]:
    """A settings screen (own numpy drawing): title bar, labels, a slider whose knob moves and a % readout."""
    out = []
    for k in range(n):
        fb = np.full((SIZE, SIZE), 0xFFFF, np.uint16)
        fb[:28, :] = 0x18C3
        text(fb, 8, 8, "SETTINGS", 0xFFFF, 2)
        for row, label in enumerate(("BRIGHTNESS", "VOLUME", "CONTRAST")):
            y = 44 + row * 64
            text(fb, 12, y, label, 0x2104, 2)
            fb[y + 26:y + 30, 16:224] = 0xC618                   # track
            value = (37 + row * 21 + (k * 3 if row == 0 else 0)) % 101
            knob = 16 + value * 200 // 100
            fb[y + 26:y + 30, 16:knob] = 0x04FF                  # filled part
            fb[y + 20:y + 36, knob - 4:knob + 5] = 0x0210        # knob
            text(fb, 180, y, "%3d%%" % value, 0x2104, 2)
        fb[220:, :] = 0xEF7D
        text(fb, 8, 226, "OK", 0x2104, 2)
        out.append(fb)
    return out


CASES = {
    "cube_flat": lambda n: cube_frames(n, flat=True),
    "cube_gouraud": lambda n: cube_frames(n, flat=False),
    "ui_slider": ui_frames,
    "gasket_drawing": gasket_frames,
    "sphere_lit": sphere_frames,
    "cube_gouraud_nodither": lambda n: cube_frames(n, flat=False, dither=False),
    "sphere_lit_nodither": lambda n: sphere_frames(n, dither=False),
}


# ---- the baselines and our encoder ---------------------------------------------------------------
def grid_bytes(prev: np.ndarray, cur: np.ndarray) -> int:
    """luma.core diff_to_previous: per grid segment, the bounding box of the difference, raw."""
    h, w = cur.shape
    sh, sw = h // GRID, w // GRID
    total = 0
    for y in range(0, h, sh):
        for x in range(0, w, sw):
            d = prev[y:y + sh, x:x + sw] != cur[y:y + sh, x:x + sw]
            if d.any():
                rows, cols = np.flatnonzero(d.any(1)), np.flatnonzero(d.any(0))
                total += 2 * (rows[-1] - rows[0] + 1) * (cols[-1] - cols[0] + 1)
    return int(total)


def measure(frames: list[np.ndarray], version: int) -> dict:
    """Encode the animation as a display would; means over frames 1.. (frame 0 is a full refresh).
    encode_ms includes packing the bands into packets (RECTS for v2)."""
    warm = Encoder(SIZE, SIZE, encodings=DEVICE_ENCODINGS, version=version)  # numba compiled outside the timing
    for fb in frames[:2]:
        _ = warm.encode(fb).packets
    enc = Encoder(SIZE, SIZE, encodings=DEVICE_ENCODINGS, version=version)
    enc.encode(frames[0])
    ours, grid, ms, cpu, used, rects, packets = [], [], [], [], set(), [], []
    for prev, fb in zip(frames, frames[1:]):
        t0, c0 = perf_counter(), thread_time()
        f = enc.encode(fb)
        n_packets = len(f.packets)
        ms.append((perf_counter() - t0) * 1e3)
        cpu.append((thread_time() - c0) * 1e3)
        used.update(f.table[:, 4].tolist())
        ours.append(f.wire_bytes + FRAME_END_BYTES)
        grid.append(grid_bytes(prev, fb))
        rects.append(len(f.table))
        packets.append(n_packets)
    return {"bytes_per_frame": float(np.mean(ours)), "max_bytes": int(max(ours)),
            "full_bytes": SIZE * SIZE * 2, "grid_bytes": float(np.mean(grid)), "encode_ms": float(np.mean(ms)),
            "encode_ms_median": float(np.median(ms)), "encode_ms_max": float(max(ms)),
            "encode_cpu_ms_median": float(np.median(cpu)), "encode_cpu_ms_max": float(max(cpu)),
            "encode_cpu_ms_min": float(min(cpu)), "raw_copy_cpu_ms_min": raw_copy_ms(frames),
            "encodings": sorted(ENC_NAMES[e] for e in used),
            "rects": float(np.mean(rects)), "packets": float(np.mean(packets))}


def raw_copy_ms(frames: list[np.ndarray]) -> float:
    """The in-run reference: least CPU ms of turning a frame into big-endian bytes (what a full
    RAW refresh costs the host), over every frame."""
    best = float("inf")
    for fb in frames:
        c0 = thread_time()
        np.ascontiguousarray(fb, dtype=">u2").tobytes()
        best = min(best, (thread_time() - c0) * 1e3)
    return best


def lag_frames(frames: list[np.ndarray], link_bps: int, version: int) -> int:
    """Longest wait (in frames) of any change when each frame may use only link_bps / BUDGET_FPS bytes."""
    enc = Encoder(SIZE, SIZE, encodings=DEVICE_ENCODINGS, version=version)
    budget = link_bps // BUDGET_FPS - FRAME_END_BYTES
    worst = 0
    for fb in frames:
        enc.encode(fb, budget=budget)
        worst = max(worst, int(enc.age.max()))
    return worst


def sim_fps(frames: list[np.ndarray], link_bps: int, version: int) -> float:
    """Frames per second through hostsim's simulated board and link (simulated time), the host
    offering protocol versions up to ``version`` (the firmware speaks 1 and 2)."""
    from tinygl.display.sim import SimDisplay

    saved, tglwire.MAX_VERSION = tglwire.MAX_VERSION, version
    try:
        d = SimDisplay("pico-st7789", bytes_per_s=link_bps, latency_s=0.001)
    finally:
        tglwire.MAX_VERSION = saved
    with d:
        assert d.session.version == version
        d.show(frames[0])
        t0 = d.link.clock()
        for fb in frames[1:]:
            d.show(fb)
        return (len(frames) - 1) / (d.link.clock() - t0)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=30)
    parser.add_argument("--case", action="append", choices=sorted(CASES))
    parser.add_argument("--no-sim", action="store_true", help="skip the (slower) hostsim runs (sim_fps)")
    parser.add_argument("--protocol", type=int, action="append", choices=[1, 2],
                        help="protocol version(s) to measure (default: 1 and 2)")
    parser.add_argument("--link", type=int, action="append", help="link rate(s) in bytes/s")
    args = parser.parse_args(argv)
    for case in args.case or list(CASES):
        frames = CASES[case](args.frames)
        for version in args.protocol or (1, 2):
            report(case, frames, version, args.link or LINKS, not args.no_sim)
    return 0


def report(case: str, frames: list[np.ndarray], version: int, links, with_sim: bool) -> None:
    m = measure(frames, version)
    for bps in links:
        fps = 1.0 / (m["bytes_per_frame"] / bps + TURNAROUND_S)
        print(json.dumps({"case": case, "protocol": version, "link_bps": bps,
                          "bytes_per_frame": round(m["bytes_per_frame"], 1),
                          "full_bytes": m["full_bytes"], "grid_bytes": round(m["grid_bytes"], 1),
                          "fps": round(fps, 2), "encode_ms": round(m["encode_ms"], 3),
                          "encode_ms_median": round(m["encode_ms_median"], 3),
                          "encode_ms_max": round(m["encode_ms_max"], 3),
                          "encode_cpu_ms_median": round(m["encode_cpu_ms_median"], 3),
                          "encode_cpu_ms_max": round(m["encode_cpu_ms_max"], 3),
                          "encode_cpu_ms_min": round(m["encode_cpu_ms_min"], 3),
                          "raw_copy_cpu_ms_min": round(m["raw_copy_cpu_ms_min"], 4),
                          "loadavg_1min": round(os.getloadavg()[0], 2),
                          "rects": round(m["rects"], 1), "packets": round(m["packets"], 1),
                          "lag_frames": lag_frames(frames, bps, version),
                          "sim_fps": round(sim_fps(frames, bps, version), 2) if with_sim else None,
                          "max_bytes": m["max_bytes"], "encodings": m["encodings"],
                          "vs_full": round(m["full_bytes"] / m["bytes_per_frame"], 2),
                          "vs_grid": round(m["grid_bytes"] / m["bytes_per_frame"], 2),
                          "renderer": "numpy (bench)" if case == "ui_slider" else "tinygl"}))
        sys.stdout.flush()


if __name__ == "__main__":
    sys.exit(main())
