# MicroPython job: the firmware's input modules and calibration fit under a real MicroPython.
import json

import buttons
import calibrate
import cst816s
import ft6x36
import joystick
import machine
import xpt2046

res = {}
BUS = machine.BUS

# viper is not compiled into the WebAssembly port: rle_fast and delta_fast must fail to import there
for name in ("rle_fast", "delta_fast"):
    try:
        __import__(name)
        res[name] = "imported"
    except SyntaxError:
        res[name] = "SyntaxError"

# buttons: A on pin 14, B on pin 15; a 20 ms bounce must not count, a 60 ms press must
b = buttons.Buttons({"B": 15, "A": 14})
ev = []
script = {0: (14, 0), 20: (14, 1), 100: (14, 0), 1300: (14, 1), 2000: (15, 0), 2030: (15, 1)}
for t in range(0, 2200, 10):
    if t in script:
        BUS.inputs[script[t][0]] = script[t][1]
    for what, i, when in b.poll(t):
        ev.append([t, what, i, when])
res["buttons"] = ev

# joystick: centre from 10 reads, dead zone, change threshold
BUS.adc[26] = 30000
BUS.adc[27] = 40000
j = joystick.Joystick(26, 27)
res["centre"] = [j.cx, j.cy]
seq = []
for x, y in ((30000, 40000), (31000, 40000), (65535, 40000), (65535, 0), (64000, 0), (30500, 40100)):
    BUS.adc[26] = x
    BUS.adc[27] = y
    seq.append(j.poll())
res["joystick"] = seq
res["scale"] = [joystick.scale(v, 30000) for v in (0, 15000, 29000, 30000, 31000, 47767, 65535)]

# XPT2046: the fake controller answers each control byte with a 12-bit value in bits 14..3
values = {0xB0: 500, 0xC0: 3000, 0xD0: [9, 1000, 1010, 1500], 0x90: [7, 2000, 2004, 2006]}
count = {}


def reply(tx):
    cmd = tx[0]
    v = values[cmd]
    if isinstance(v, list):
        k = count.get(cmd, 0)
        count[cmd] = k + 1
        v = v[k % len(v)]
    r = v << 3
    return bytes((0, (r >> 8) & 0xFF, r & 0xFF))


BUS.spi_reply = reply
t = xpt2046.XPT2046(machine.SPI(0), 14, None, 40_000_000)
res["xpt"] = t.read()
values[0xB0] = 0  # light touch: z = Z1 + 4095 - Z2 = 0 + 4095 - 4000 < 400
values[0xC0] = 4000
res["xpt_light"] = t.read()
res["best2"] = [xpt2046.best_two_average(*v) for v in ((10, 12, 90), (90, 10, 12), (5, 100, 7))]

# FT6x36 and CST816S register parsing
i2c = machine.I2C(0)
i2c.regs[(0x38, 0x02)] = bytes((1, 0x81, 0x23, 0x10, 0x45, 0x30))  # 1 touch, contact, x=0x123, y=0x045
f = ft6x36.FT6x36(i2c)
res["ft"] = f.read()
i2c.regs[(0x38, 0x02)] = bytes((0, 0, 0, 0, 0, 0))
res["ft_none"] = f.read()
i2c.regs[(0x15, 0x01)] = bytes((5, 1, 0x00, 0x78, 0x00, 0x3C))
c = cst816s.CST816S(i2c)
res["cst"] = [c.read(), c.gesture]
del i2c.regs[(0x15, 0x01)]  # asleep: no answer on I2C
res["cst_asleep"] = c.read()

# calibration fit
raw = [(3500.0, 400.0), (2000.0, 3600.0), (700.0, 2000.0)]
screen = [(36, 36), (204, 120), (120, 204)]
res["fit"] = list(calibrate.fit(raw, screen))

# the whole calibration routine on a fake 240x240 panel: targets drawn, matrix stored in a file
import bus
import st7789


class Touch:
    """Presses each target's raw point (raw = 4000 - 15 x, 100 + 16 y) for a few samples."""

    def __init__(self):
        self.script = []
        for fx, fy in calibrate.TARGETS:
            x, y = int(fx * 240), int(fy * 240)
            self.script += [(4000 - 15 * x, 100 + 16 * y, 900)] * 9 + [None] * 2

    def read(self):
        return self.script.pop(0) if self.script else None


BUS.panel_cs = 9
BUS.panel_dc = 8
panel = st7789.ST7789(bus.PanelBus(machine.SPI(1), 9, 8, 12, 13), 240, 240)
panel.init()
BUS.take()
m = calibrate.run(panel, Touch(), path="cal.txt", poll_ms=1)
res["cal"] = list(m)
res["cal_file"] = list(calibrate.load("cal.txt"))
windows, _ = BUS.take()
res["cal_windows"] = len(windows)

# every other firmware module at least compiles and imports under MicroPython
import device
import ili9341
import inputs
import linkio
import main
import st7735
res["imported"] = True
print(json.dumps(res))
