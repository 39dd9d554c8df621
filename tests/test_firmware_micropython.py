"""The firmware under two real MicroPythons (tests/micropython_runtimes.py): the WebAssembly port
(npm @micropython/micropython-webassembly-pyscript, pinned in tests/mpwasm/package.json; no native
emitter, so the portable decode loops run) and the unix port with the viper emitter (the binary
named by TINYGL_MICROPYTHON; there the viper fast paths are selected and executed).

Jobs in tests/mpwasm/ feed the unmodified firmware (device.py, rle.py, delta.py, tglwire.py, the
input modules) packets made by the host encoder (tinygl.link.encoder) and print what the fake panel bus
saw as JSON; expected values come from the host's images, zlib and hand arithmetic.
"""
from __future__ import annotations

import json
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest

from micropython_runtimes import FIRMWARE, runtime
from tinygl.firmware import tglwire as w


@pytest.fixture(scope="module", params=["wasm", "unix"])
def mp(request):
    """Each test runs once per MicroPython."""
    return runtime(request.param)


def emitter(mp) -> str:
    """The decode loops the firmware's self-test must pick on this MicroPython."""
    return "viper" if mp.viper else "portable"


def be_bytes(a: np.ndarray) -> bytes:
    return np.ascontiguousarray(a, dtype=">u2").tobytes()


def test_micropython_protocol_decoder_and_frame_crc(mp, tmp_path):
    from tinygl.link.encoder import Encoder

    W = H = 240
    rng = np.random.default_rng(7)
    img1 = np.zeros((H, W), np.uint16)
    img1[:, :] = 0x001F                                            # solid blue: SOLID bands
    img1[40:120, :] = (np.arange(W, dtype=np.uint16) // 8) << 11   # stripes: RLE bands
    img1[150:170, 10:200] = rng.integers(0, 0x10000, (20, 190), dtype=np.uint16)  # noise: RAW
    img2 = img1.copy()
    img2[100:130, 50:90] = 0xF800
    img2[200:203, 7:9] = rng.integers(0, 0x10000, (3, 2), dtype=np.uint16)

    enc = Encoder(W, H, encodings=w.ENCMASK_RAW | w.ENCMASK_RLE | w.ENCMASK_SOLID)  # DELTA: its own test
    stream = bytearray(w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 4242)))
    seq = 0
    expect_windows = []
    encodings = set()
    frame_crcs = []
    for n, img in enumerate((img1, img2), start=1):
        ef = enc.encode(img)
        for b in ef.bands:
            stream += w.build_packet(w.RECT, seq, b.payload())
            seq += 1
            encodings.add(b.encoding)
            px = be_bytes(img[b.y:b.y + b.h, b.x:b.x + b.w])
            expect_windows.append([b.x, b.x + b.w - 1, b.y, b.y + b.h - 1, len(px), zlib.crc32(px)])
        crc = zlib.crc32(be_bytes(img))
        assert crc == ef.crc
        frame_crcs.append(crc)
        stream += w.build_packet(w.FRAME_END, seq, w.pack_frame_end(n, crc))
        seq += 1
    assert encodings == {w.ENC_RAW, w.ENC_RLE, w.ENC_SOLID}
    # a FRAME_END with a wrong CRC is reported as a mismatch
    stream += w.build_packet(w.FRAME_END, seq, w.pack_frame_end(3, frame_crcs[-1] ^ 1))
    seq += 1
    stream += w.build_packet(w.PING, seq, w.pack_ping(0xC0FFEE))
    seq += 1

    res = mp.run_job(tmp_path, "job_protocol.py",
                  {"stream.bin": bytes(stream),
                   "config.json": json.dumps({"board": "pico_st7789", "chunk": 97}).encode()})
    assert res["emitter"] == emitter(mp)  # the WebAssembly port: the fallback; the unix port: viper
    assert res["crc_emitter"] == emitter(mp)  # the frame CRC's fold of row CRCs (shadowcrc.py)
    assert res["windows"] == expect_windows
    # a running device drops the self-tests, and the portable loops where viper replaced them
    loops = [f"{m}._{f}" for m in ("delta", "rle", "tdelta") for f in ("count", "expand")] + ["shadowcrc._fold"]
    assert res["left"] == ([] if mp.viper else sorted(loops))
    assert res["crc_errors"] == 0 and res["header_errors"] == 0
    up = [(t, s, bytes.fromhex(p)) for t, _, s, p in res["up"]]
    info = [w.unpack_info(p) for t, s, p in up if t == w.INFO]
    assert info[0]["flags"] == w.INFO_BOOT | w.INFO_CHECKS_CRC and info[0]["session"] == 0
    assert info[1]["session"] == 4242 and (info[1]["width"], info[1]["height"]) == (240, 240)
    acks = [w.unpack_ack(p) for t, s, p in up if t == w.ACK]
    assert acks == [(i + 1, info[1]["window"]) for i in range(seq)]  # credits = the board's window
    done = [w.unpack_frame_done(p) for t, s, p in up if t == w.FRAME_DONE]
    assert done == [(1, frame_crcs[0], w.DONE_MATCH), (2, frame_crcs[1], w.DONE_MATCH),
                    (3, frame_crcs[1], w.DONE_MISMATCH)]
    pong = [w.unpack_pong(p) for t, s, p in up if t == w.PONG]
    assert len(pong) == 1 and pong[0][0] == 0xC0FFEE


def test_micropython_decodes_delta_rects(mp, tmp_path):
    """DELTA bands (the band encoder with use_delta, as for a device announcing ENCMASK_DELTA)
    of a dithered shaded image and a moving patch decode exactly; a short stream is an ERROR."""
    from tinygl.link import bands

    W = H = 240
    y, x = np.mgrid[0:H, 0:W]
    r = np.clip(x * 31 // (W - 1) + ((x + y) & 1), 0, 31)
    g = np.clip(y * 63 // (H - 1) + (x & 1), 0, 63)
    b = np.clip((x + y) * 31 // (W + H - 2) + (y & 1), 0, 31)
    img1 = ((r << 11) | (g << 5) | b).astype(np.uint16)
    img2 = img1.copy()
    img2[37:101, 13:190] = img1[37:101, 13:190][::-1, ::-1]
    out = np.empty(3 * W * H + 16, np.uint8)
    tab = np.empty((W * H + 1, 7), np.int64)
    stream = bytearray(w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 5)))
    seq = 0
    expect_windows, crcs, encodings = [], [], set()
    for n, (img, rect) in enumerate(((img1, [0, 0, W - 1, H - 1]), (img2, [13, 37, 189, 100])), 1):
        nb, _ = bands.encode_rects(img, np.array([rect], np.int32), 2039, True, True, out, tab, True, bands.NO_PREV,
                                    False, False)
        for bx, by, bw, bh, enc, off, ln in tab[:nb].tolist():
            payload = w.pack_rect_header(bx, by, bw, bh, enc) + out[off:off + ln].tobytes()
            stream += w.build_packet(w.RECT, seq, payload)
            seq += 1
            encodings.add(enc)
            px = be_bytes(img[by:by + bh, bx:bx + bw])
            expect_windows.append([bx, bx + bw - 1, by, by + bh - 1, len(px), zlib.crc32(px)])
        crcs.append(zlib.crc32(be_bytes(img)))
        stream += w.build_packet(w.FRAME_END, seq, w.pack_frame_end(n, crcs[-1]))
        seq += 1
    assert encodings == {w.ENC_DELTA}
    short = bytes(w.delta_encode(be_bytes(img2[:1, :3])))   # 3 pixels for a 2x2 rect
    stream += w.build_packet(w.RECT, seq, w.pack_rect_header(0, 0, 2, 2, w.ENC_DELTA) + short)
    res = mp.run_job(tmp_path, "job_protocol.py",
                  {"stream.bin": bytes(stream),
                   "config.json": json.dumps({"board": "pico_st7789", "chunk": 1500}).encode()})
    assert res["delta_emitter"] == emitter(mp)
    assert res["windows"] == expect_windows
    up = [(t, bytes.fromhex(p)) for t, _, s, p in res["up"]]
    assert w.unpack_info(up[0][1])["encodings"] & w.ENCMASK_DELTA
    done = [w.unpack_frame_done(p) for t, p in up if t == w.FRAME_DONE]
    assert done == [(1, crcs[0], w.DONE_MATCH), (2, crcs[1], w.DONE_MATCH)]
    errors = [w.unpack_error(p) for t, p in up if t == w.ERROR]
    assert len(errors) == 1 and errors[0][:2] == (w.ERR_RLE, seq) and "DELTA" in errors[0][2]


def test_micropython_decodes_v2_rects_packets(mp, tmp_path):
    """Protocol v2 under MicroPython: a HELLO offering v1..v2 gets v2, RECTS packets (the host
    encoder's, several rectangles each, every encoding) draw exactly the windows the host meant,
    and a RECTS whose second entry overruns the payload draws its first and reports an ERROR."""
    from tinygl.link.encoder import Encoder

    W = H = 240
    rng = np.random.default_rng(3)
    y, x = np.mgrid[0:H, 0:W]
    img1 = (((x * 31 // W) << 11) | ((y * 63 // H) << 5) | ((x + y) & 1)).astype(np.uint16)  # DELTA
    img1[:40, :] = 0x001F                                                   # SOLID
    img1[50:70, :] = (np.arange(W, dtype=np.uint16) // 8) << 11             # RLE
    img1[100:110, 20:200] = rng.integers(0, 0x10000, (10, 180), dtype=np.uint16)  # RAW
    img2 = img1.copy()
    for k in range(12):  # scattered small changes: many rectangles per RECTS packet
        img2[8 + 19 * k:12 + 19 * k, 11 * k:11 * k + 7] = 0xF81F + k
    announced = w.ENCMASK_RAW | w.ENCMASK_RLE | w.ENCMASK_SOLID | w.ENCMASK_DELTA | w.ENCMASK_TDELTA
    enc = Encoder(W, H, 2048, encodings=announced, version=2)  # what pico_st7789 offers: no HDELTA
    stream = bytearray(w.build_packet(w.HELLO, 0, w.pack_hello(1, 2, 77)))
    seq, expect_windows, crcs, encodings, per_packet = 0, [], [], set(), []
    for n, img in enumerate((img1, img2), start=1):
        ef = enc.encode(img)
        for ptype, payload in ef.packets:
            assert ptype == w.RECTS
            stream += w.build_packet(ptype, seq, payload)
            seq += 1
            per_packet.append(len(list(w.rects_entries(payload))))
        for b in ef.bands:
            encodings.add(b.encoding)
            px = be_bytes(img[b.y:b.y + b.h, b.x:b.x + b.w])
            expect_windows.append([b.x, b.x + b.w - 1, b.y, b.y + b.h - 1, len(px), zlib.crc32(px)])
        crcs.append(ef.crc)
        stream += w.build_packet(w.FRAME_END, seq, w.pack_frame_end(n, ef.crc))
        seq += 1
    assert {w.ENC_SOLID, w.ENC_DELTA} <= encodings and max(per_packet) >= 12
    first = w.pack_rects_entry(0, 0, 2, 1, w.ENC_SOLID, 2) + b"\x12\x34"
    stream += w.build_packet(w.RECTS, seq, first + w.pack_rects_entry(0, 1, 2, 1, w.ENC_RAW, 4) + b"\x00\x01")
    expect_windows.append([0, 1, 0, 0, 4, zlib.crc32(b"\x12\x34\x12\x34")])
    res = mp.run_job(tmp_path, "job_protocol.py",
                  {"stream.bin": bytes(stream),
                   "config.json": json.dumps({"board": "pico_st7789", "chunk": 333}).encode()})
    assert res["windows"] == expect_windows
    up = [(t, bytes.fromhex(p)) for t, _, s, p in res["up"]]
    info = [w.unpack_info(p) for t, p in up if t == w.INFO]
    assert info[-1]["version"] == 2 and (info[-1]["min_version"], info[-1]["max_version"]) == (1, 2)
    assert info[-1]["encodings"] == announced
    done = [w.unpack_frame_done(p) for t, p in up if t == w.FRAME_DONE]
    assert done == [(1, crcs[0], w.DONE_MATCH), (2, crcs[1], w.DONE_MATCH)]
    errors = [w.unpack_error(p) for t, p in up if t == w.ERROR]
    assert len(errors) == 1 and errors[0][:2] == (w.ERR_BAD_PAYLOAD, seq) and "overruns" in errors[0][2]


def random_pixels(rng: np.random.Generator) -> np.ndarray:
    """Pixels with runs, small steps (DELTA's short forms) and noise, in random proportions."""
    n = int(rng.integers(1, 700))
    kind = rng.integers(0, 3, n)
    steps = np.where(kind == 0, 0, np.where(kind == 1, rng.integers(-3, 4, n) * 0x0821,
                                            rng.integers(0, 0x10000, n)))
    return (np.cumsum(steps) + int(rng.integers(0, 0x10000))).astype(np.uint16)


def test_micropython_fast_and_portable_decoders_agree(mp, tmp_path):
    """Random RLE and DELTA streams (tglwire's reference encoders) decode to the original pixels
    (CRC from zlib) with the loops the self-test picked, and identically with the portable
    loops, across output chunk sizes; on the unix port the picked loops are the viper ones."""
    rng = np.random.default_rng(13)
    streams, want_crcs, want_counts = bytearray(), [], []
    for i in range(400):
        px = be_bytes(random_pixels(rng))
        kind = 1 + (i & 1)                                       # 1 RLE, 2 DELTA
        enc = bytes(w.rle_encode(px) if kind == 1 else w.delta_encode(px))
        streams += bytes([kind]) + len(enc).to_bytes(4, "little") + enc
        want_crcs.append(zlib.crc32(px))
        want_counts.append(len(px) // 2)
    res = mp.run_job(tmp_path, "job_codecs.py", {"streams.bin": bytes(streams),
                                                "config.json": json.dumps({"chunks": [4, 62, 1500]}).encode()})
    assert res["rle_emitter"] == res["delta_emitter"] == emitter(mp)
    assert res["counts"] == want_counts
    assert res["crcs"] == want_crcs
    assert res["mismatches"] == 0


def test_micropython_tdelta_decoders_match_the_host_reference(mp, tmp_path):
    """TDELTA under MicroPython: 1,500 host-encoded streams over random shadow frames and 1,500
    random byte strings decode, chunk by chunk into the shadow, to what tglwire's reference
    gives (CRCs from zlib), alike on the loops the self-test picked (viper on the unix port)
    and the portable ones, and the shadow changes only inside the rectangle."""
    from test_tdelta import random_case
    from tinygl.link import codec

    rng = np.random.default_rng(21)
    cases, want = bytearray(), []
    for i in range(3000):
        shadow, x, y, rw, rh, cur = random_case(rng)
        prev = be_bytes(shadow[y:y + rh, x:x + rw])
        if i % 2:
            src = bytes(rng.integers(0, 256, int(rng.integers(0, 60)), dtype=np.uint8))
            if len(src) and rng.random() < 0.7:
                src = bytes([src[0] % 16]) + src[1:]       # a table that passes, mostly
        else:
            src = codec.tdelta_encode(cur, shadow[y:y + rh, x:x + rw])
        try:
            got = bytes(w.tdelta_decode(src, prev))
            after = shadow.copy()
            after[y:y + rh, x:x + rw] = np.frombuffer(got, ">u2").reshape(rh, rw)
            want.append((True, rw * rh, zlib.crc32(got), zlib.crc32(be_bytes(after))))
        except ValueError:   # rejected by the reference: the device's count must reject it too
            want.append((False, rw * rh, 0, zlib.crc32(be_bytes(shadow))))
        sh_, sw_ = shadow.shape
        cases += np.array([sw_, sh_, x, y, rw, rh, len(src)], "<u2").tobytes() + be_bytes(shadow) + src
    res = mp.run_job(tmp_path, "job_tdelta.py", {"cases.bin": bytes(cases),
                                                "config.json": json.dumps({"chunks": [4, 62, 1024]}).encode()})
    assert res["emitter"] == emitter(mp)
    assert res["mismatches"] == 0
    assert len(res["counts"]) == len(want) == 3000
    assert sum(ok for ok, *_ in want) > 1500   # the host's streams and a few random ones decode
    for (ok, n, crc, shadow_crc), count, got, got_shadow in zip(want, res["counts"], res["crcs"], res["shadow_crcs"]):
        if ok:
            assert (count, got, got_shadow) == (n, crc, shadow_crc)
        else:   # not the rectangle's size: nothing decoded, the shadow untouched
            assert count != n and got == 0 and got_shadow == shadow_crc


def test_micropython_recovers_from_corruption_and_reorder(mp, tmp_path):
    solid = w.pack_rect_header(10, 20, 30, 4, w.ENC_SOLID) + b"\x12\x34"
    good = w.build_packet(w.RECT, 0, solid)
    bad = bytearray(good)
    bad[20] ^= 0x04  # one flipped bit in the colour: CRC fails, nothing drawn
    later = w.build_packet(w.RECT, 1, w.pack_rect_header(0, 0, 1, 1, w.ENC_SOLID) + b"\xff\xff")
    px = b"\x00\x01" * 3
    short_rle = w.build_packet(w.RECT, 1, w.pack_rect_header(0, 0, 2, 2, w.ENC_RLE) + bytes(w.rle_encode(px)))
    stream = (w.build_packet(w.RECT, 0, solid)                      # before HELLO: NAK reason 3
              + w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 1))
              + bytes(bad) + later                                  # corrupt, then out of order
              + good + good                                         # the retransmission, a duplicate
              + short_rle)                                          # RLE underfills 2x2: ERROR
    res = mp.run_job(tmp_path, "job_protocol.py",
                  {"stream.bin": stream,
                   "config.json": json.dumps({"board": "pico_st7789", "chunk": 5}).encode()})
    assert res["windows"] == [[10, 39, 20, 23, 240, zlib.crc32(b"\x12\x34" * 120)]]
    assert res["crc_errors"] == 1
    up = [(t, bytes.fromhex(p)) for t, _, s, p in res["up"]]
    window = w.unpack_info(up[0][1])["window"]
    replies = [(t, p) for t, p in up if t != w.INFO]
    assert replies[0] == (w.NAK, w.pack_nak(0, w.NAK_NOT_HANDSHAKEN))
    assert replies[1] == (w.NAK, w.pack_nak(0, w.NAK_CORRUPT))
    # the out-of-order packet for the same expected seq gets no second NAK (no storms)
    assert replies[2] == (w.ACK, w.pack_ack(1, window))
    assert replies[3] == (w.ACK, w.pack_ack(1, window))   # duplicate: ACK again, not drawn again
    code, seq, text = w.unpack_error(replies[4][1])
    assert (code, seq) == (w.ERR_RLE, 1) and "2x2" in text
    assert replies[5] == (w.ACK, w.pack_ack(2, window))    # the bad RLE still counts as processed
    assert len(replies) == 6


def test_micropython_input_modules(mp, tmp_path):
    res = mp.run_job(tmp_path, "job_inputs.py", {})
    fast = "imported" if mp.viper else "SyntaxError"  # no viper in the WebAssembly port
    assert res["rle_fast"] == fast and res["delta_fast"] == fast
    # [poll time, what (1 down, 2 up, 3 long), index, event time]: the 20 ms bounce at t=0 and
    # the 30 ms tap on B are filtered; A pressed at 100 is reported at 150 stamped 100, long at
    # 100 + 1000, released at 1300 (reported 1350)
    assert res["buttons"] == [[150, 1, 0, 100], [1100, 3, 0, 1100], [1350, 2, 0, 1300]]
    assert res["centre"] == [30000, 40000]

    def scale(raw, c):  # hand formula: 5 % dead zone, each side of the centre scaled separately
        f = (raw - c) / ((65535 - c) if raw > c else c)
        if abs(f) < 0.05:
            return 0
        return int((abs(f) - 0.05) / 0.95 * 32767) * (1 if f > 0 else -1)

    assert res["scale"] == [scale(v, 30000) for v in (0, 15000, 29000, 30000, 31000, 47767, 65535)]
    assert res["joystick"] == [None, None, [32767, 0], [32767, -32767],
                               [scale(64000, 30000), -32767], [0, 0]]
    # XPT2046: first conversion discarded, two closest of three averaged, z = Z1 + 4095 - Z2
    assert res["xpt"] == [1005, 2005, 500 + 4095 - 3000]
    assert res["xpt_light"] is None
    assert res["best2"] == [11, 11, 6]
    assert res["ft"] == [0x123, 0x045, 0x30] and res["ft_none"] is None
    assert res["cst"] == [[120, 60, 0], 5] and res["cst_asleep"] is None
    raw = np.array([[3500.0, 400.0, 1], [2000.0, 3600.0, 1], [700.0, 2000.0, 1]])
    screen = np.array([[36, 36], [204, 120], [120, 204]], float)
    want = np.concatenate([np.linalg.solve(raw, screen[:, 0]), np.linalg.solve(raw, screen[:, 1])])
    np.testing.assert_allclose(res["fit"], want, rtol=1e-9, atol=1e-9)
    # calibrate.run: the fake sensor reads raw = (4000 - 15 x, 100 + 16 y), so the stored matrix
    # is its inverse: x = (4000 - rx) / 15, y = (ry - 100) / 16
    inv = [-1 / 15, 0, 4000 / 15, 0, 1 / 16, -100 / 16]
    np.testing.assert_allclose(res["cal"], inv, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(res["cal_file"], inv, rtol=1e-9, atol=1e-9)
    # per target: clear screen + two crosshair strokes; then the final clear
    assert res["cal_windows"] == 3 * 3 + 1
    assert res["imported"] is True


@pytest.mark.parametrize("march", ["armv6m", "xtensawin"])  # RP2040 (Cortex-M0+), ESP32-S3
def test_viper_decoder_and_all_modules_compile_for_the_boards(tmp_path, march):
    """The real MicroPython cross-compiler accepts every module, the viper loops' type checks
    included, for both boards' CPUs (the unix-port tests execute them only on x86-64)."""
    mpy_cross = pytest.importorskip("mpy_cross", reason="pip install mpy-cross (MicroPython's compiler)")
    exe = Path(mpy_cross.__file__).parent / "mpy-cross"
    sources = sorted(FIRMWARE.glob("*.py")) + sorted((FIRMWARE / "boards").glob("*.py"))
    assert any(p.name == "rle_fast.py" for p in sources)
    for src in sources:
        out = tmp_path / (src.stem + ".mpy")
        r = subprocess.run([str(exe), "-march=" + march, "-o", str(out), str(src)],
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, "%s: %s" % (src.name, r.stderr + r.stdout)
        assert out.read_bytes()[:1] == b"M"  # .mpy header


@pytest.mark.parametrize("board,size,inputs", [
    ("pico_st7789", (240, 240), w.INPUT_BUTTONS),
    ("pico_ili9341", (320, 240), w.INPUT_TOUCH),
    ("esp32s3_st7789", (240, 320), w.INPUT_TOUCH | w.INPUT_JOYSTICK | w.INPUT_BUTTONS),
])
def test_micropython_every_board_boots_and_checks_a_frame(mp, tmp_path, board, size, inputs):
    W, H = size
    colour = b"\x84\x10"
    stream = (w.build_packet(w.HELLO, 0, w.pack_hello(1, 1, 9))
              + w.build_packet(w.RECT, 0, w.pack_rect_header(0, 0, W, H, w.ENC_SOLID) + colour)
              + w.build_packet(w.FRAME_END, 1, w.pack_frame_end(1, zlib.crc32(colour * (W * H)))))
    res = mp.run_job(tmp_path, "job_protocol.py",
                  {"stream.bin": stream, "config.json": json.dumps({"board": board, "chunk": 512}).encode()})
    assert res["windows"] == [[0, W - 1, 0, H - 1, W * H * 2, zlib.crc32(colour * (W * H))]]
    up = [(t, bytes.fromhex(p)) for t, _, s, p in res["up"]]
    info = w.unpack_info(up[0][1])
    assert (info["width"], info["height"], info["inputs"]) == (W, H, inputs)
    assert info["flags"] & w.INFO_CHECKS_CRC
    done = [w.unpack_frame_done(p) for t, p in up if t == w.FRAME_DONE]
    assert done == [(1, zlib.crc32(colour * (W * H)), w.DONE_MATCH)]


def test_micropython_hdelta_decoders_match_the_host_reference(mp, tmp_path):
    """HDELTA under MicroPython: 250 host-encoded streams and 250 damaged ones (test_hdelta's
    cases) are accepted exactly when tglwire's reference decodes them and decode to its pixels
    (CRCs from zlib), alike on the loops the self-test picked (viper on the unix port) and the
    portable ones, in three chunk sizes."""
    from test_hdelta import hostile, random_pixels
    from tinygl.link import codec

    rng = np.random.default_rng(22)
    cases, want = bytearray(), []
    for i in range(500):
        px = random_pixels(rng)
        src = codec.hdelta_encode(px)
        if i % 2:
            src = hostile(rng, src)
        try:
            want.append((True, zlib.crc32(bytes(w.hdelta_decode(src, len(px))))))
        except ValueError:
            want.append((False, 0))
        cases += np.array([len(px), len(src)], "<u2").tobytes() + src
    res = mp.run_job(tmp_path, "job_hdelta.py", {"cases.bin": bytes(cases),
                                                "config.json": json.dumps({"chunks": [4, 62, 1024]}).encode()})
    assert res["emitter"] == emitter(mp)
    assert res["mismatches"] == 0
    assert sum(ok for ok, _ in want) > 250
    assert list(zip(res["accepted"], res["crcs"])) == want
