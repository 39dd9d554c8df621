"""A compiled program's generated module is named after all the code compiled into it: an edit to a helper its shader
calls, in the shader's own file or another, gives a new module (else the old machine code stays cached on disk)."""
import importlib
import sys
import textwrap

from tinygl.pipeline.fused import module_name

SHADER = '''
from tinygl.shaders.compiled import compiled_fragment_shader
import nameprobe_tone as tone
from nameprobe_mix import mix_in


@compiled_fragment_shader(varyings={"fColor": "vec4"})
def shade(v, u, b):
    return (tone.red(), mix_in(v.fColor[1]), 0.0, 1.0)
'''


def _write(path, text):
    path.write_text(textwrap.dedent(text))


def _probe(tmp_path, monkeypatch):
    _write(tmp_path / "nameprobe_tone.py", "from numba import njit\n\n@njit\ndef red():\n    return 0.25\n")
    _write(tmp_path / "nameprobe_mix.py", "from numba import njit\nfrom nameprobe_deep import half\n\n"
                                      "@njit\ndef mix_in(g):\n    return half(g)\n")
    _write(tmp_path / "nameprobe_deep.py", "from numba import njit\n\n@njit\ndef half(g):\n    return 0.5 * g\n")
    _write(tmp_path / "nameprobe_other.py", "from numba import njit\n\n@njit\ndef unused():\n    return 1.0\n")
    _write(tmp_path / "nameprobe_shader.py", SHADER)
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in [n for n in sys.modules if n.startswith("nameprobe_")]:
        del sys.modules[name]                            # another test's files
    return importlib.import_module("nameprobe_shader").shade


def test_the_name_follows_every_file_the_shader_calls_into(tmp_path, monkeypatch):
    shade = _probe(tmp_path, monkeypatch)
    names = [module_name("src", None, shade)]
    for file, old, new in (("nameprobe_tone.py", "0.25", "0.75"),      # through a module attribute
                           ("nameprobe_deep.py", "0.5 *", "0.25 *"),   # two calls away, through an imported name
                           ("nameprobe_shader.py", "0.0, 1.0", "0.0, 0.5")):
        path = tmp_path / file
        path.write_text(path.read_text().replace(old, new))
        names.append(module_name("src", None, shade))
    assert len(set(names)) == len(names)


def test_an_edit_the_shader_cannot_reach_keeps_the_name(tmp_path, monkeypatch):
    shade = _probe(tmp_path, monkeypatch)
    before = module_name("src", None, shade)
    path = tmp_path / "nameprobe_other.py"
    path.write_text(path.read_text().replace("1.0", "2.0"))
    assert module_name("src", None, shade) == before
    assert module_name("other source", None, shade) != before
