"""Board buttons as keys: which keyCode a button's keydown carries, so the book's keydown
listeners (keys 1, 2, 3 of section 3.6.4) run unchanged on a board with a few buttons."""
from __future__ import annotations

# DOM keyCodes of the keys a button name stands for by default.
NAMED_KEYS = {"UP": ("ArrowUp", 38), "DOWN": ("ArrowDown", 40), "LEFT": ("ArrowLeft", 37),
              "RIGHT": ("ArrowRight", 39), "CTRL": ("Enter", 13), "ENTER": ("Enter", 13),
              "OK": ("Enter", 13), "BACK": ("Escape", 27)}


def key_for(name: str) -> tuple[str, int]:
    """(key, keyCode) for a key given as a DOM key name or a single character ("1" -> ("1", 49))."""
    for key, code in NAMED_KEYS.values():
        if name == key:
            return key, code
    if len(name) == 1:
        return name, ord(name.upper())
    raise ValueError("unknown key %r: use one character or one of %s"
                     % (name, ", ".join(sorted({k for k, _ in NAMED_KEYS.values()}))))


def default_keymap(button_names: list[str]) -> dict[str, tuple[str, int]]:
    """Button name -> (key, keyCode): arrows and Enter for the 5-way switch, else the name's letter."""
    keys = {}
    for name in button_names:
        if name.upper() in NAMED_KEYS:
            keys[name] = NAMED_KEYS[name.upper()]
        elif name[:1].isalnum():
            keys[name] = key_for(name[0])
    return keys


def build_keymap(button_names: list[str], overrides: dict[str, str] | None = None) -> dict[str, tuple[str, int]]:
    """The default keymap with ``overrides`` (button name -> key, e.g. {"A": "1", "B": "2"}) applied."""
    keys = default_keymap(button_names)
    for name, key in (overrides or {}).items():
        if name not in button_names:
            raise ValueError("keymap names button %r; the board has %s" % (name, ", ".join(button_names) or "none"))
        keys[name] = key_for(key)
    return keys
