"""Board configurations: one module per board, each holding one BOARD dict (docs/hardware.md)."""

NAMES = ("pico_st7789", "pico_ili9341", "esp32s3_st7789")


def load(name):
    """The BOARD dict of boards/<name>.py (name as in config.py, e.g. "pico_st7789")."""
    if name not in NAMES:
        raise ValueError("unknown board %r; known: %s" % (name, ", ".join(NAMES)))
    pkg = __import__("boards." + name)
    return getattr(pkg, name).BOARD
