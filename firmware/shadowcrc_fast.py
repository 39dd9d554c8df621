"""Viper version of shadowcrc._fold (same contract, see shadowcrc.py).

Importing this raises SyntaxError on ports without the viper emitter (the WebAssembly port);
shadowcrc.py then keeps its portable loop. shadowcrc.py also self-tests it before using it.
"""
import micropython


@micropython.viper
def fold(crcs, rows: int, op) -> uint:
    c = ptr32(crcs)
    m = ptr32(op)
    acc = uint(c[0])
    r = 1
    while r < rows:
        x = acc
        acc = uint(0)
        j = 0
        while x:
            if x & uint(1):
                acc ^= uint(m[j])
            x >>= 1
            j += 1
        acc ^= uint(c[r])
        r += 1
    return acc
