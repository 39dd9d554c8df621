"""firmware/tglwire.py: packet layout by hand, streaming parser resync, reference RLE by hand."""
import struct
import zlib

import pytest

from tinygl.firmware import tglwire as w


def test_packet_layout_by_hand():
    pkt = w.build_packet(w.RECT, 0x1234, b"\x01\x02\x03", flags=5)
    assert pkt[:2] == b"TG"
    assert pkt[2] == 0x10 and pkt[3] == 5
    assert struct.unpack_from("<HH", pkt, 4) == (0x1234, 3)
    assert struct.unpack_from("<H", pkt, 8)[0] == zlib.crc32(pkt[:8]) & 0xFFFF
    assert pkt[10:13] == b"\x01\x02\x03"
    assert struct.unpack_from("<I", pkt, 13)[0] == zlib.crc32(pkt[:13])
    assert len(pkt) == 3 + w.OVERHEAD == 17


def test_check_header_catches_corrupt_length():
    pkt = bytearray(w.build_packet(w.PING, 7, w.pack_ping(99)))
    assert w.check_header(pkt, 0) == 4
    pkt[6] ^= 0x40  # length field
    assert w.check_header(pkt, 0) == -1
    assert w.check_header(b"TG\x00", 0) == -1


def test_parser_splits_and_resyncs():
    a = w.build_packet(w.ACK, 0, w.pack_ack(3, 4))
    b = w.build_packet(w.NAK, 0, w.pack_nak(3, 1))
    bad = bytearray(w.build_packet(w.PONG, 0, w.pack_pong(1, 2)))
    bad[12] ^= 1  # payload bit flip -> CRC error
    stream = b"\x00TGxx" + a + bytes(bad) + b"TG" + b
    p = w.Parser(max_payload=512)
    got = []
    for i in range(len(stream)):  # one byte at a time
        for t, f, s, pl in p.packets(stream[i:i + 1]):
            got.append((t, bytes(pl)))
    assert got == [(w.ACK, w.pack_ack(3, 4)), (w.NAK, w.pack_nak(3, 1))]
    assert p.crc_errors == 1
    assert p.packets_ok == 2


def test_parser_rejects_oversized_and_space_commit():
    p = w.Parser(max_payload=8)
    big = w.build_packet(w.INFO, 0, bytes(9))
    ok = w.build_packet(w.ACK, 0, w.pack_ack(1, 1))
    mv = p.space()
    data = big + ok
    mv[:len(data)] = data
    p.commit(len(data))
    pkts = [(t, bytes(pl)) for t, _, _, pl in p]
    assert pkts == [(w.ACK, w.pack_ack(1, 1))]
    assert p.oversize_errors == 1


def test_parser_large_stream_many_packets():
    pkts = [w.build_packet(w.RECT, i, bytes([i % 256]) * (i * 37 % 2000)) for i in range(50)]
    stream = b"".join(pkts)
    p = w.Parser()
    seqs = [s for _, _, s, _ in p.packets(stream)]
    assert seqs == list(range(50))


def test_seq_diff_wraps():
    assert w.seq_diff(1, 0xFFFF) == 2
    assert w.seq_diff(0xFFFF, 1) == -2
    assert w.seq_diff(5, 5) == 0


def px(*vals):
    return b"".join(struct.pack(">H", v) for v in vals)


@pytest.mark.parametrize("pixels, expected", [
    ((1, 1, 1), b"\x81" + px(1)),                          # run of 3: c = 3 + 0x7E
    ((1, 2, 3), b"\x02" + px(1, 2, 3)),                    # literal of 3: c = 2
    ((1, 2, 2, 3), b"\x00" + px(1) + b"\x80" + px(2) + b"\x00" + px(3)),
    ((7,), b"\x00" + px(7)),
    ((), b""),
])
def test_rle_by_hand(pixels, expected):
    assert bytes(w.rle_encode(px(*pixels))) == expected
    assert bytes(w.rle_decode(expected, len(pixels))) == px(*pixels)


def test_rle_run_and_literal_limits():
    run = px(*([9] * 131))  # 129 + 2
    assert bytes(w.rle_encode(run)) == b"\xff" + px(9) + b"\x80" + px(9)
    run = px(*([9] * 130))  # 129 + single -> literal of 1
    assert bytes(w.rle_encode(run)) == b"\xff" + px(9) + b"\x00" + px(9)
    lit = px(*range(130))
    enc = bytes(w.rle_encode(lit))
    assert enc == b"\x7f" + px(*range(128)) + b"\x01" + px(128, 129)


def test_rle_decode_rejects_bad_streams():
    with pytest.raises(ValueError):
        w.rle_decode(b"\x81" + px(1), 2)  # overrun
    with pytest.raises(ValueError):
        w.rle_decode(b"\x81" + px(1), 4)  # underfill
    with pytest.raises(ValueError):
        w.rle_decode(b"\x05" + px(1), 6)  # truncated literal
    with pytest.raises(ValueError):
        w.rle_decode(b"\x90", 17)  # truncated run


def test_payload_round_trips():
    info = w.pack_info(w.INFO_BOOT | w.INFO_CHECKS_CRC, 240, 240, 1, 8192, 2048, 4, 7, 5, 0xDEADBEEF,
                       "fw 1.0", "pico-st7789", "st7789")
    assert len(info) == w.INFO_FIXED_SIZE + 3 + 6 + 11 + 6 + 2  # + the (min, max) version range
    d = w.unpack_info(info)
    assert (d["min_version"], d["max_version"]) == (1, 1)
    assert w.unpack_info(info[:-2])["max_version"] == 1  # a device from before the range: its version
    assert (d["version"], d["flags"], d["width"], d["rotation"], d["session"]) == (1, 3, 240, 1, 0xDEADBEEF)
    assert (d["firmware"], d["board"], d["panel"]) == ("fw 1.0", "pico-st7789", "st7789")
    with pytest.raises(ValueError):
        w.unpack_info(info[:-1])
    assert w.unpack_hello(w.pack_hello(1, 1, 42)) == (1, 1, 42)
    assert w.unpack_rect_header(w.pack_rect_header(1, 2, 3, 4, 1)) == (1, 2, 3, 4, 1)
    assert w.unpack_frame_done(w.pack_frame_done(9, 0xFFFFFFFF, 1)) == (9, 0xFFFFFFFF, 1)
    assert w.unpack_event(w.pack_event(w.EV_TOUCH_DOWN, 1000, -3, 17, 500)) == (1, 1000, (-3, 17, 500))
    assert w.unpack_event(w.pack_event(w.EV_BUTTON_LONG, 5, 2)) == (7, 5, (2,))
    assert w.unpack_error(w.pack_error(2, 77, "rect out of bounds")) == (2, 77, "rect out of bounds")
    with pytest.raises(ValueError):
        w.unpack_event(b"\x63\x00\x00\x00\x00")
    with pytest.raises(ValueError):
        w.unpack_ack(b"\x01")


def forged_headers(count, n=w.DEFAULT_MAX_PAYLOAD):
    """Headers with a valid hcheck, each announcing n payload bytes, one after the other."""
    out = bytearray()
    for k in range(count):
        h = bytearray(struct.pack("<BBBBHHH", w.MAGIC0, w.MAGIC1, w.RECT, 0, k, n, 0))
        struct.pack_into("<H", h, 8, zlib.crc32(h[:8]) & 0xFFFF)
        out += h
    return bytes(out)


def test_forged_headers_cost_bounded_crc_work(monkeypatch):
    """A stream of valid-looking headers over garbage once cost ~200 CRC bytes per byte received;
    the parser's CRC credit bounds it to CRC_CREDIT_PER_BYTE (plus its saved-up credit), and a
    real packet after the attack still parses."""
    spent = []
    monkeypatch.setattr(w, "crc32", lambda b, *a: (spent.append(len(b)), zlib.crc32(b, *a))[1])
    p = w.Parser()
    attack = forged_headers(3000)
    good = w.build_packet(w.PING, 5, w.pack_ping(9))
    got = [(t, s) for t, f, s, _ in p.packets(attack + bytes(w.DEFAULT_MAX_PAYLOAD + 14) + good)]
    total_in = len(attack) + w.DEFAULT_MAX_PAYLOAD + 14 + len(good)
    crc_bytes = sum(n for n in spent if n > 8)  # header checks are 8 bytes each
    assert crc_bytes <= w.CRC_CREDIT_PER_BYTE * total_in + w.CRC_CREDIT_PACKETS * (w.DEFAULT_MAX_PAYLOAD + 14)
    assert got == [(w.PING, 5)]
