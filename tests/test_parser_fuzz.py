"""Fuzzing what the device side can send: the parser and the session never crash, bad input is counted."""
import zlib

from hypothesis import given, settings, strategies as st

from tinygl.firmware import tglwire as w
from tinygl.link.errors import DeviceReset, ProtocolVersionError
from tinygl.link.session import Session


class Pipe:
    """Transport whose reads return scripted chunks; writes are recorded."""

    def __init__(self, chunks):
        self.chunks = list(chunks)
        self.t = 0.0
        self.sent = []

    def write(self, data):
        self.sent.append(bytes(data))

    def read(self, max_bytes, timeout):
        self.t += 0.001
        return self.chunks.pop(0) if self.chunks else b""

    def clock(self):
        return self.t

    def close(self):
        pass


def valid_device_packets():
    info = w.pack_info(0, 240, 240, 0, 8192, 2048, 4, 7, 7, 0, "fw", "board", "panel")
    return [
        w.build_packet(w.ACK, 0, w.pack_ack(0, 4)),
        w.build_packet(w.NAK, 0, w.pack_nak(0, w.NAK_CORRUPT)),
        w.build_packet(w.FRAME_DONE, 0, w.pack_frame_done(1, 0x12345678, 0)),
        w.build_packet(w.PONG, 0, w.pack_pong(7, 1000)),
        w.build_packet(w.ERROR, 0, w.pack_error(w.ERR_RLE, 3, "rle overrun")),
        w.build_packet(w.EVENT, 0, w.pack_event(w.EV_TOUCH_DOWN, 5, 1, 2, 3)),
        w.build_packet(w.EVENT, 1, w.pack_event(w.EV_BUTTON_UP, 6, 0)),
        w.build_packet(w.INFO, 0, info),
    ]


def chunked(data, cuts):
    cuts = sorted({c % (len(data) + 1) for c in cuts}) if data else []
    out, prev = [], 0
    for c in cuts + [len(data)]:
        out.append(data[prev:c])
        prev = c
    return [c for c in out if c]


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=600), st.lists(st.integers(0, 10**6), max_size=8))
def test_parser_survives_any_bytes(data, cuts):
    p = w.Parser(w.UPSTREAM_MAX_PAYLOAD)
    got = []
    for chunk in chunked(data, cuts):
        for t, f, s, payload in p.packets(chunk):
            got.append((t, f, s, bytes(payload)))
    for t, f, s, payload in got:  # anything accepted really is a well-formed packet
        pkt = w.build_packet(t, s, payload, f)
        assert pkt in data
        assert len(payload) <= w.UPSTREAM_MAX_PAYLOAD
    assert p.buffered() <= len(p.buf)


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 7), st.binary(max_size=40)), min_size=1, max_size=12),
       st.lists(st.integers(0, 10**6), max_size=6))
def test_valid_packets_survive_garbage_between_them(items, cuts):
    pkts = valid_device_packets()
    stream, want = b"", []
    for i, garbage in items:
        stream += garbage + pkts[i]
        want.append(pkts[i])
    p = w.Parser(w.UPSTREAM_MAX_PAYLOAD)
    got = [w.build_packet(t, s, bytes(pl), f) for c in chunked(stream, cuts) for t, f, s, pl in p.packets(c)]
    it = iter(got)  # every embedded packet is recovered, in order (garbage may add nothing valid)
    assert all(any(g == pk for g in it) for pk in want)


mutation = st.sampled_from(["truncate", "flip", "duplicate", "swap", "oversize", "none"])


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 7), mutation, st.integers(0, 10**6)), min_size=1, max_size=15),
       st.lists(st.integers(0, 10**6), max_size=6))
def test_session_counts_mutated_device_streams(ops, cuts):
    pkts = valid_device_packets()
    seq, damaged = [], 0
    for i, how, r in ops:
        pkt = bytearray(pkts[i])
        if how == "truncate":
            pkt = pkt[:r % len(pkt)]
            damaged += 1
        elif how == "flip":
            pkt[r % len(pkt)] ^= 1 << (r % 8)
            damaged += 1
        elif how == "duplicate":
            seq.append(bytes(pkt))
        elif how == "swap" and seq:
            seq[-1], pkt = bytes(pkt), bytearray(seq[-1])
        elif how == "oversize":
            pkt = bytearray(w.build_packet(w.EVENT, 0, bytes(w.UPSTREAM_MAX_PAYLOAD + 1 + r % 100)))
            damaged += 1
        seq.append(bytes(pkt))
    stream = b"".join(seq)
    pipe = Pipe(chunked(stream, cuts))
    s = Session(pipe, "fuzz")
    s.info = w.unpack_info(pkts[-1][10:-4])
    for _ in range(len(pipe.chunks) + 1):
        s.poll(0.01)
    assert s.parser.packets_ok <= len(seq)
    if damaged:
        bad = s.parser_errors + s.counters["bad_payloads"] + s.counters["dup_events"] + s.counters["event_gaps"]
        # a truncated packet followed by nothing just waits in the buffer
        assert bad > 0 or s.parser.buffered() > 0 or s.parser.packets_ok < len(seq)


types = st.sampled_from([w.ACK, w.NAK, w.FRAME_DONE, w.PONG, w.ERROR, w.EVENT, w.INFO, 0x00, 0x7F, 0xFF])


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(types, st.integers(0, 0xFFFF), st.binary(max_size=64)), min_size=1, max_size=10))
def test_session_never_crashes_on_well_framed_nonsense(items):
    pipe = Pipe([w.build_packet(t, s, p) for t, s, p in items])
    sess = Session(pipe, "fuzz")
    try:
        for _ in items:
            sess.poll(0.01)
    except (DeviceReset, ProtocolVersionError):
        pass  # the two legitimate reactions to an INFO (BOOT / other version) or NAK 'not handshaken'
    c = sess.counters
    assert c["bad_payloads"] + c["unexpected"] + c["device_errors"] + sess.parser.packets_ok >= 1


def test_garbage_frames_are_counted_not_crashing():
    good = w.build_packet(w.PONG, 0, w.pack_pong(1, 2))
    flipped = bytearray(good)
    flipped[12] ^= 0xFF
    short_info = w.build_packet(w.INFO, 0, b"\x01\x00")
    no_strings = w.pack_info(0, 1, 1, 0, 1, 1, 1, 1, 0, 0, "", "", "")[:-5]  # 3 strings, version range
    bad_utf8 = w.build_packet(w.INFO, 0, no_strings + b"\x01\xff\x00\x00")  # firmware name 0xFF
    unknown = w.build_packet(0x99, 0, b"")
    pipe = Pipe([bytes(flipped) + short_info + bad_utf8 + unknown + good])
    s = Session(pipe, "x")
    s._ping_tokens = {1: 0.0}  # as while ping() waits for token 1
    s.poll(0.01)
    assert s.parser.crc_errors == 1 and s.counters["bad_payloads"] == 2 and s.counters["unexpected"] == 1
    assert s._pongs == {1: 2}
    assert zlib.crc32(good[:-4]) == int.from_bytes(good[-4:], "little")
