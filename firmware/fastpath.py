"""Choosing a decoder's ``@micropython.viper`` fast path at import, shared by rle.py, delta.py, tdelta.py and hdelta.py.

The fast module is used only on a real MicroPython (not where hostsim emulates viper) and only
if it decodes a known stream exactly; otherwise the portable loops stay.
"""
import sys


def emulated_viper():
    """True where viper is emulated (hostsim): there ptr8 is a runtime builtin, while on a real
    MicroPython it exists only inside viper code, and the portable loops are faster than the
    emulation."""
    try:
        ptr8  # noqa: F821 - deliberately probing for the name
    except NameError:
        return False
    return True


def selftest(count_fn, expand_fn, new_state, start, src, want, pixels, chunk, extra=()):
    """True if ``count_fn``/``expand_fn`` decode ``src`` to ``want`` (``pixels`` pixels), resuming
    across output chunks of ``chunk`` bytes, with the codec's ``new_state``/``start`` helpers;
    ``extra``: further arguments of expand_fn (TDELTA's table and shadow)."""
    if count_fn(src, 0, len(src)) != pixels or count_fn(src, 0, len(src) - 1) != -1:
        return False
    st = new_state()
    start(st, 0, len(src))
    out = bytearray(chunk)
    got = bytearray()
    while True:
        n = expand_fn(src, memoryview(out), st, *extra)
        if not n:
            break
        got.extend(out[:n])
    return bytes(got) == want


def fast_module(fast_name, passes):
    """The viper module ``fast_name`` if this is a real MicroPython, it imports and ``passes(module)``
    (its self-test) is true; else None (the portable loops stay)."""
    if sys.implementation.name == "micropython" and not emulated_viper():
        try:
            fast = __import__(fast_name)
            if passes(fast):
                return fast
        except Exception:  # SyntaxError where viper is not compiled in, MemoryError, ...
            pass
    return None


PORTABLE_OF = ("count", "expand", "fold", "check", "fill")  # a decoder's chosen NAME; _NAME is its portable loop


def release(module):
    """Delete from a decoder module what a running device no longer needs: its self-test data and
    functions, and each portable loop ``_NAME`` whose ``NAME`` is another function (the viper code
    that passed). The Device does this once built, on MicroPython only: on a Pico it is heap (about
    2.6 KB over the decoders, measured in bench/README.md)."""
    for name in [k for k in dir(module) if k.lstrip("_").lower().startswith("selftest")]:
        delattr(module, name)
    for name in PORTABLE_OF:
        fn = getattr(module, "_" + name, None)
        if fn is not None and getattr(module, name, fn) is not fn:
            delattr(module, "_" + name)


def choose(count, expand, new_state, start, fast_name, src, want, pixels, chunk, extra=()):
    """(count, expand, emitter name): the viper module ``fast_name``'s functions if they pass the
    self-test here, else the portable ``count``/``expand``."""
    fast = fast_module(fast_name, lambda m: selftest(m.count, m.expand, new_state, start, src, want, pixels,
                                                     chunk, extra))
    if fast is not None:
        return fast.count, fast.expand, "viper"
    return count, expand, "portable"
