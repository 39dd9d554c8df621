"""Joystick ADC readings, button contact bounce, and scripted gestures on the simulated clock."""
from tinygl.hostsim.bus import Nets
from tinygl.hostsim.clock import SimClock
from tinygl.hostsim.gestures import Gestures
from tinygl.hostsim.inputs import Button, Joystick
from tinygl.hostsim.panels import screen_to_glass
from tinygl.hostsim.touch import TouchSurface


def test_joystick_centre_rails_and_u16_scaling():
    js = Joystick(seed=3, centre=(0.512, 0.489), noise_lsb12=3)
    c = [js.read12(0) for _ in range(20)]
    assert all(abs(v - round(0.512 * 4095)) <= 3 for v in c)
    js.set(1, -1)
    assert js.read12(0) >= 4092 and js.read12(1) <= 3
    v = js.read_u16(0)
    assert v >> 4 == js.read12(0) or abs((v >> 4) - 4095) <= 3
    assert (v & 0xF) == (v >> 12)                       # 12 -> 16 bit by replicating the top nibble
    assert [Joystick(seed=5).read12(0) for _ in range(3)] == [Joystick(seed=5).read12(0) for _ in range(3)]


def debounced_presses(levels, hold_us=50_000):
    """A 50 ms debouncer written independently: a change counts once it has held for hold_us."""
    stable, cand, since, presses = 1, 1, 0, 0
    for t, level in levels:
        if level != cand:
            cand, since = level, t
        if cand != stable and t - since >= hold_us:
            stable = cand
            presses += stable == 0
    return presses


def test_button_bounces_then_settles():
    clock = SimClock()
    net = Nets()["btn"]
    net.set_pull(1)
    btn = Button(clock, net, seed=7, bounce_us=4_000)
    edges = []
    net.watch(lambda lv: edges.append((clock.now_us, lv)))
    btn.click(hold_ms=200, at_us=10_000)
    samples = []
    for t in range(0, 400_000, 500):
        clock.run_until(t)
        samples.append((t, net.level()))
    falling = [t for t, lv in edges if lv == 0]
    assert len(falling) >= 2                            # the contact chatters
    assert all(10_000 <= t <= 14_001 for t in falling[:-1] if t < 100_000)
    assert all(lv == 0 for t, lv in samples if 14_100 <= t < 214_000)   # release at 14_001 + 200 ms
    assert all(lv == 1 for t, lv in samples if t >= 218_100)
    assert debounced_presses(samples) == 1


def test_gestures_tap_drag_in_rotated_screen_coordinates():
    clock = SimClock()
    surface = TouchSurface(clock, 240, 320)
    log = []
    surface.watch(lambda: log.append((clock.now_us, surface.down, surface.x, surface.y)))
    g = Gestures(clock, surface, lambda x, y: screen_to_glass(x, y, 1, 240, 320))
    end = g.tap(10, 20, at_ms=5, hold_ms=80)
    clock.run_until(end)
    # Rotation 1 screen (10, 20) is glass (239 - 20, 10).
    assert log[0] == (5000, True, 219.0, 10.0) and log[-1][:2] == (85000, False)
    log.clear()
    end = g.drag(0, 0, 100, 0, at_ms=100, duration_ms=100, step_ms=10)
    clock.run_until(end)
    xs = [(x, y) for _, down, x, y in log if down]
    assert xs[0] == (239.0, 0.0) and xs[-1] == (239.0, 100.0) and len(xs) == 11
    assert not log[-1][1]
