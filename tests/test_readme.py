"""The README's porting example runs as printed and draws the triangle it promises."""
import re
from pathlib import Path

import numpy as np


def test_readme_porting_example_runs_and_draws_a_red_triangle(capsys):
    text = (Path(__file__).parents[1] / "README.md").read_text()
    block = re.search(r"## Porting the book's programs.*?```python\n(.*?)```", text, re.S).group(1)
    namespace: dict = {}
    exec(compile(block, "README.md", "exec"), namespace)
    fb = namespace["fb"]
    assert fb.shape == (240, 240)
    # the triangle (-1,-1), (0,1), (1,-1) covers half the panel, red on white
    red = np.count_nonzero(fb == 0xF800)
    assert red + np.count_nonzero(fb == 0xFFFF) == fb.size
    assert abs(red / fb.size - 0.5) < 0.01
    assert fb[-1, 120] == 0xF800 and fb[0, 0] == 0xFFFF  # bottom centre inside, top corner outside
    assert re.fullmatch(r"0x[0-9a-f]+\n", capsys.readouterr().out)


def test_readme_pillow_snippet_puts_the_drawing_on_the_glass():
    text = (Path(__file__).parents[1] / "README.md").read_text()
    block = re.search(r"so 2-D drawing needs no GL:\n\n```python\n(.*?)```", text, re.S).group(1)
    namespace: dict = {}
    exec(compile(block, "README.md", "exec"), namespace)
    glass = namespace["display"].board.glass()              # what the simulated panel showed
    navy, orange = (0 << 11) | (0 << 5) | 16, (31 << 11) | (41 << 5) | 0   # (0, 0, 128) and (255, 165, 0) rounded
    assert glass[5, 5] == navy and glass[120, 120] == orange
    assert np.count_nonzero(glass == orange) > 0.3 * glass.size   # the disc, radius 80: pi 80^2 / 240^2 = 0.35
