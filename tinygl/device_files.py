"""The files a board gets: the firmware modules its main.py imports (with only its own panel and touch
drivers), its board config, a config.py naming it, and a device copy of the wire module.

The wire module has one source (firmware/tglwire.py) shared by host and board; the device copy
drops the top-level functions and classes no device module reaches (the encoders, the host's
packers and parsers of device packets), found from the names the other device modules use.
"""
from __future__ import annotations

import ast
import hashlib
import io
import shutil
import subprocess
import tempfile
import tokenize
from pathlib import Path

from tinygl.firmware import tglwire
from tinygl.hostsim.board import board_module_name, load_board_config

FIRMWARE_DIR = Path(tglwire.__file__).resolve().parent
KEEP_SOURCE = {"main.py", "config.py"}  # main.py is what boots; config.py is edited by hand
MPY_ARCH = {"rp2": ("armv6m", 4), "esp32": ("xtensawin", 10)}  # mpy-cross -march name, .mpy arch number
PANEL_DRIVERS = {"st7789", "ili9341", "st7735"}
TOUCH_DRIVERS = {"xpt2046", "ft6x36", "cst816s"}
WIRE = "tglwire"


def _imports(path: Path) -> set[str]:
    """Top-level module names a firmware file imports anywhere (including inside functions)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            names.add(node.module.split(".")[0])
    return names


def firmware_modules(board: str) -> list[str]:
    """The firmware/*.py modules main.py reaches for ``board``: drivers limited to the board's own."""
    config = load_board_config(board)
    wanted = {config["panel"]["driver"]}
    touch = config.get("touch") or {}
    if touch.get("driver"):
        wanted.add(touch["driver"])
    unwanted = ((PANEL_DRIVERS | TOUCH_DRIVERS) - wanted) | (set() if config.get("joystick") else {"joystick"})
    seen, todo = set(), ["main"]
    while todo:
        name = todo.pop()
        path = FIRMWARE_DIR / f"{name}.py"
        if name in seen or name in unwanted or not path.is_file():
            continue
        seen.add(name)
        todo += sorted(_imports(path))
        if (FIRMWARE_DIR / f"{name}_fast.py").is_file():  # fastpath.choose imports NAME_fast by name
            todo.append(f"{name}_fast")
    seen.discard("boards")   # a package, handled by board_files
    seen.discard("config")   # written per board
    return sorted(seen)


def _wire_names_used(modules: list[str]) -> set[str]:
    """Names of the wire module the device modules use (``w.X``, ``tglwire.X``, ``from tglwire import X``)."""
    used = set()
    for name in modules:
        if name == WIRE:
            continue
        tree = ast.parse((FIRMWARE_DIR / f"{name}.py").read_text())
        aliases = {WIRE}
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                aliases |= {a.asname or a.name for a in node.names if a.name == WIRE}
            elif isinstance(node, ast.ImportFrom) and node.module == WIRE:
                used |= {a.name for a in node.names}
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in aliases:
                used.add(node.attr)
    return used


def _private_consts(source: str, keep: set[str]) -> str:
    """``source`` with each public ``NAME = const(...)`` not in ``keep`` renamed ``_NAME`` everywhere
    (NAME tokens only): MicroPython inlines such a constant and, unlike a public one, does not
    keep it as a module global (a name and a dict entry of heap on the device)."""
    tree = ast.parse(source)
    private = {t.id for n in tree.body if isinstance(n, ast.Assign) and isinstance(n.value, ast.Call)
               and isinstance(n.value.func, ast.Name) and n.value.func.id == "const"
               for t in n.targets if isinstance(t, ast.Name) and not t.id.startswith("_") and t.id not in keep}
    out = []
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type == tokenize.NAME and tok.string in private:
            tok = tok._replace(string="_" + tok.string)
        out.append(tok)
    return tokenize.untokenize(out)


def _assigned_names(node: ast.AST) -> list[str]:
    """The names a top-level ``NAME = ...`` / ``A, B = ...`` binds that the device copy may drop
    when nothing reaches them (not ``const()``: those are inlined, see _private_consts)."""
    if not isinstance(node, ast.Assign) or (isinstance(node.value, ast.Call) and isinstance(node.value.func, ast.Name)
                                            and node.value.func.id == "const"):
        return []
    names = []
    for t in node.targets:
        elts = t.elts if isinstance(t, ast.Tuple) else [t]
        if not all(isinstance(e, ast.Name) for e in elts):
            return []
        names += [e.id for e in elts]
    return names


def device_wire_source(modules: list[str]) -> str:
    """firmware/tglwire.py without the top-level defs and tables that nothing on the device
    reaches (the encoders and their tables), and its constants that no other device module names
    made private (see _private_consts)."""
    source = (FIRMWARE_DIR / f"{WIRE}.py").read_text()
    tree = ast.parse(source)
    droppable = {}                             # name -> the top-level def or assignment binding it
    for node in tree.body:
        names = [node.name] if isinstance(node, (ast.FunctionDef, ast.ClassDef)) else _assigned_names(node)
        droppable.update((n, node) for n in names)

    def names_in(node: ast.AST) -> set[str]:
        return {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}

    reached = set(_wire_names_used(modules))
    for node in tree.body:                   # constants and imports stay; what they name stays too
        if node not in droppable.values():
            reached |= names_in(node)
    todo = [n for n in reached if n in droppable]
    while todo:
        for name in names_in(droppable[todo.pop()]):
            if name in droppable and name not in reached:
                reached.add(name)
                todo.append(name)
    kept = {id(droppable[n]) for n in reached if n in droppable}
    lines = source.splitlines(keepends=True)
    unreached = {id(d): d for d in droppable.values() if id(d) not in kept}.values()
    for node in sorted(unreached, key=lambda d: -d.lineno):
        first = min([node.lineno] + [d.lineno for d in getattr(node, "decorator_list", [])]) - 1
        end = node.end_lineno
        while end < len(lines) and not lines[end].strip():   # and the blank lines after it
            end += 1
        del lines[first:end]
    return _private_consts("".join(lines), _wire_names_used(modules))


def board_files(board: str) -> dict[str, bytes]:
    """Device path -> contents of everything ``tinygl flash`` copies for ``board``."""
    modules = firmware_modules(board)
    files = {f"{m}.py": (FIRMWARE_DIR / f"{m}.py").read_bytes() for m in modules if m != WIRE}
    files[f"{WIRE}.py"] = device_wire_source(modules).encode()
    module = board_module_name(board)
    files["boards/__init__.py"] = (FIRMWARE_DIR / "boards" / "__init__.py").read_bytes()
    files[f"boards/{module}.py"] = (FIRMWARE_DIR / "boards" / f"{module}.py").read_bytes()
    files["config.py"] = f'"""Which board this device is (written by tinygl flash)."""\nBOARD = "{module}"\n'.encode()
    return files


def board_arch(board: str) -> tuple[str, int]:
    """(mpy-cross -march, .mpy arch number) of the board's CPU: RP2040 Cortex-M0+ or ESP32-S3 Xtensa."""
    return MPY_ARCH["esp32" if board.startswith("esp32") else "rp2"]


def mpy_cross_exe() -> str:
    """MicroPython's compiler: the one the mpy-cross package bundles, else mpy-cross on PATH."""
    try:
        import mpy_cross
        bundled = Path(mpy_cross.__file__).parent / "mpy-cross"
        if bundled.is_file():
            return str(bundled)
    except ImportError:
        pass
    found = shutil.which("mpy-cross")
    if found is None:
        raise ModuleNotFoundError("--mpy needs MicroPython's compiler: pip install mpy-cross", name="mpy_cross")
    return found


def precompiled(files: dict[str, bytes], board: str) -> dict[str, bytes]:
    """``files`` with each flat module but main.py and config.py compiled to .mpy for the board's CPU
    (viper code needs -march); boards/ stays source, as it is read as text by nothing but import."""
    march = board_arch(board)[0]
    exe = mpy_cross_exe()
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for path, data in files.items():
            if path in KEEP_SOURCE or "/" in path:
                out[path] = data
                continue
            src = Path(tmp) / path
            src.write_bytes(data)
            dst = src.with_suffix(".mpy")
            # -s: the name tracebacks show; -O3: no line numbers (tracebacks name the function
            # only) and no asserts, about 2 KB less bytecode, which on a Pico is heap
            cmd = [exe, f"-march={march}", "-O3", "-s", path, "-o", str(dst), str(src)]
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
            if r.returncode:
                raise ValueError(f"mpy-cross failed on {path}: {(r.stderr or r.stdout).strip()}")
            out[path[:-3] + ".mpy"] = dst.read_bytes()
    return out


def mpy_mismatch(data: bytes, device_mpy: int) -> str | None:
    """Why a .mpy cannot load on a MicroPython whose ``sys.implementation._mpy`` is ``device_mpy``
    (version | sub-version << 8 | arch << 10); None if it can. The header is "M", version, then
    arch << 2 | sub-version, set only for files with native (viper) code."""
    version, flags = data[1], data[2]
    if data[:1] != b"M" or version != device_mpy & 0xFF:
        return f".mpy version {version}, the board reads version {device_mpy & 0xFF}"
    arch, sub = flags >> 2, flags & 3
    if arch and (arch != device_mpy >> 10 or sub != (device_mpy >> 8) & 3):
        return f"native code for arch {arch} (sub-version {sub}); the board is arch {device_mpy >> 10} " \
               f"(sub-version {(device_mpy >> 8) & 3})"
    return None


def boot_grace_ms() -> int:
    """firmware/main.py's BOOT_GRACE_MS: after a reset, Ctrl-C (0x03 in any byte sent) still stops it."""
    tree = ast.parse((FIRMWARE_DIR / "main.py").read_text())
    for node in tree.body:
        names = [t.id for t in getattr(node, "targets", ()) if isinstance(t, ast.Name)]
        if isinstance(node, ast.Assign) and names == ["BOOT_GRACE_MS"]:
            return int(ast.literal_eval(node.value))
    raise ValueError("firmware/main.py defines no BOOT_GRACE_MS")


def sha256_hex(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()
