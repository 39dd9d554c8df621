"""Touch controllers' transactions against the datasheet formulas (XPT2046, FT6x36, CST816S)."""
import pytest

from tinygl.hostsim.bus import I2cBus, Nets, SpiBus
from tinygl.hostsim.clock import SimClock
from tinygl.hostsim.touch import CST816S, FT6x36, PointMapping, RawMapping, TouchSurface, XPT2046


def xpt_rig(noise=0, mapping=RawMapping(), seed=0):
    clock = SimClock()
    nets = Nets()
    surface = TouchSurface(clock, 240, 320)
    chip = XPT2046(clock, surface, nets["irq"], mapping=mapping, noise=noise, seed=seed)
    bus = SpiBus(clock)
    bus.baudrate = 2_000_000
    nets["cs"].drive_mcu(1)
    bus.attach(chip, nets["cs"])
    return clock, nets, surface, chip, bus


def xfer(nets, bus, data):
    nets["cs"].drive_mcu(0)
    out = bus.transfer(bytes(data))
    nets["cs"].drive_mcu(1)
    return out


def test_xpt2046_24_clock_conversion_layout():
    clock, nets, surface, chip, bus = xpt_rig()
    surface.press(120, 80)
    out = xfer(nets, bus, [0xD0, 0, 0])
    assert out[1] & 0x80 == 0 and out[2] & 0x07 == 0        # busy bit, then 12 bits, then zeros
    x = ((out[1] << 8) | out[2]) >> 3
    assert x == round(200 + 120 / 239 * 3700)               # glass fraction along x over 200..3900
    out = xfer(nets, bus, [0x90, 0, 0])
    assert ((out[1] << 8) | out[2]) >> 3 == round(200 + 80 / 319 * 3700)


def test_xpt2046_16_clock_overlapped_and_8_bit():
    clock, nets, surface, chip, bus = xpt_rig()
    surface.press(0, 319)
    out = xfer(nets, bus, [0xD0, 0, 0x90, 0, 0])           # Y's control byte rides on X's last byte
    assert ((out[1] << 8) | out[2]) >> 3 == 200
    assert ((out[3] << 8) | out[4]) >> 3 == 3900
    out = xfer(nets, bus, [0xD8, 0, 0])                    # MODE=1: 8-bit conversion
    v8 = ((out[1] << 8) | out[2]) >> 7
    assert v8 == 200 >> 4


def test_xpt2046_pressure_and_penirq():
    clock, nets, surface, chip, bus = xpt_rig()
    assert nets["irq"].level() == 1
    def z():
        z1 = ((lambda o: ((o[1] << 8) | o[2]) >> 3)(xfer(nets, bus, [0xB0, 0, 0])))
        z2 = ((lambda o: ((o[1] << 8) | o[2]) >> 3)(xfer(nets, bus, [0xC0, 0, 0])))
        return z1 + 4095 - z2
    assert z() < 100
    surface.press(10, 10, pressure=0.5)
    assert nets["irq"].level() == 0
    assert z() > 400
    xfer(nets, bus, [0xD3, 0, 0])                          # PD1 PD0 = 11: PENIRQ disabled
    assert nets["irq"].level() == 1
    xfer(nets, bus, [0xD0, 0, 0])
    assert nets["irq"].level() == 0
    surface.release()
    assert nets["irq"].level() == 1


def test_xpt2046_noise_is_seeded_and_filterable():
    def readings(seed):
        clock, nets, surface, chip, bus = xpt_rig(noise=6, seed=seed)
        surface.press(100, 100)
        vals = []
        for ch in (0x90, 0xD0) * 4:
            out = xfer(nets, bus, [ch, 0, 0, ch, 0, 0, ch, 0, 0])
            vals.append([((out[i] << 8) | out[i + 1]) >> 3 for i in (1, 4, 7)])
        return vals
    a, b, c = readings(1), readings(1), readings(2)
    assert a == b and a != c
    truth = {0: round(200 + 100 / 319 * 3700), 1: round(200 + 100 / 239 * 3700)}
    for i, (first, r2, r3) in enumerate(a):
        t = truth[i % 2]
        assert abs(first - t) >= 18                        # unsettled first conversion after a switch
        assert abs((r2 + r3) / 2 - t) <= 6                 # discard first, average the rest


def test_raw_mapping_swap_and_invert():
    m = RawMapping(swap_xy=True, invert_x=True)
    assert m.raw(0, 0, 240, 320) == (3900, 200)            # X channel measures glass y, reversed
    assert m.raw(239, 319, 240, 320) == (200, 3900)


def ft_rig():
    clock = SimClock()
    nets = Nets()
    surface = TouchSurface(clock, 240, 320)
    chip = FT6x36(clock, surface, nets["int"], mapping=PointMapping(240, 320))
    bus = I2cBus(clock)
    bus.attach(0x38, chip)
    return clock, nets, surface, bus


def test_ft6x36_registers():
    clock, nets, surface, bus = ft_rig()
    assert bus.scan() == [0x38]
    bus.write(0x38, b"\xA3")
    assert bus.read(0x38, 1) == b"\x36"
    bus.write(0x38, b"\x02")
    assert bus.read(0x38, 1)[0] & 0x0F == 0
    surface.press(200, 300)
    assert nets["int"].level() == 0
    bus.write(0x38, b"\x02")
    r = bus.read(0x38, 5)
    assert r[0] == 1
    assert r[1] >> 6 == 0 and ((r[1] & 0x0F) << 8 | r[2]) == 200     # press down, X
    assert ((r[3] & 0x0F) << 8 | r[4]) == 300
    bus.write(0x38, b"\x03")
    assert bus.read(0x38, 1)[0] >> 6 == 2                            # contact
    surface.release()
    bus.write(0x38, b"\x02")
    r = bus.read(0x38, 2)
    assert r[0] == 0 and r[1] >> 6 == 1 and nets["int"].level() == 1  # lift up


def cst_rig():
    clock = SimClock()
    nets = Nets()
    nets["rst"].drive_mcu(1)
    surface = TouchSurface(clock, 240, 240)
    chip = CST816S(clock, surface, nets["int"], nets["rst"])
    bus = I2cBus(clock)
    bus.attach(0x15, chip)
    return clock, nets, surface, bus, chip


def test_cst816s_report_and_gestures():
    clock, nets, surface, bus, chip = cst_rig()
    bus.write(0x15, b"\xA7")
    assert bus.read(0x15, 1) == b"\xB4"
    surface.press(30, 40)
    bus.write(0x15, b"\x01")
    r = bus.read(0x15, 6)
    assert r[1] == 1 and ((r[2] & 0x0F) << 8 | r[3]) == 30 and ((r[4] & 0x0F) << 8 | r[5]) == 40
    clock.advance(100_000)
    surface.release()
    bus.write(0x15, b"\x01")
    assert bus.read(0x15, 1) == b"\x05"                              # click
    surface.press(10, 100)
    clock.advance(50_000)
    surface.move(120, 104)
    surface.release()
    bus.write(0x15, b"\x01")
    assert bus.read(0x15, 1) == b"\x04"                              # swipe right
    surface.press(50, 50)
    clock.advance(1_100_000)
    surface.release()
    bus.write(0x15, b"\x01")
    assert bus.read(0x15, 1) == b"\x0C"                              # long press


def test_cst816s_sleeps_two_seconds_after_last_touch():
    clock, nets, surface, bus, chip = cst_rig()
    surface.press(5, 5)
    surface.release()
    clock.advance(1_900_000)
    bus.write(0x15, b"\x02")                                        # still awake
    clock.advance(200_000)
    with pytest.raises(OSError):
        bus.write(0x15, b"\x02")
    assert bus.scan() == []
    surface.press(5, 5)                                             # a touch wakes it
    bus.write(0x15, b"\x02")
    assert bus.read(0x15, 1) == b"\x01"
    surface.release()
    bus.write(0x15, b"\xE5\x03")                                    # deep sleep: only RST wakes
    surface.press(5, 5)
    with pytest.raises(OSError):
        bus.read(0x15, 1)
    nets["rst"].drive_mcu(0)
    clock.advance(10_000)
    nets["rst"].drive_mcu(1)
    assert bus.read(0x15, 1) is not None


def test_xpt2046_overclocked_reads_garbage():
    clock, nets, surface, chip, bus = xpt_rig()
    surface.press(120, 160)
    truth = round(200 + 120 / 239 * 3700)
    good = [((o[1] << 8) | o[2]) >> 3 for o in (xfer(nets, bus, [0xD0, 0, 0]) for _ in range(5))]
    assert set(good) == {truth}
    bus.baudrate = 40_000_000                                   # left at the panel's clock
    bad = [((o[1] << 8) | o[2]) >> 3 for o in (xfer(nets, bus, [0xD0, 0, 0]) for _ in range(5))]
    assert max(abs(v - truth) for v in bad) > 100
    assert any("XPT2046" in line for line in bus.log)
