"""EventTarget: the DOM's addEventListener / removeEventListener / dispatchEvent, for the window,
the widgets and the logical devices (the book's ``canvas.addEventListener("click", ...)``)."""
from __future__ import annotations

from typing import Any, Callable

Listener = Callable[[Any], Any]


class EventTarget:
    """Listeners by event type, called in the order they were added with the event as argument."""

    def __init__(self) -> None:
        self._listeners: dict[str, list[Listener]] = {}

    def addEventListener(self, type: str, listener: Listener) -> None:
        """Call ``listener(event)`` for every event of ``type`` (adding the same one twice is a no-op)."""
        if not callable(listener):
            raise TypeError("addEventListener(%r, ...): the listener must be callable" % (type,))
        listeners = self._listeners.setdefault(type, [])
        if listener not in listeners:
            listeners.append(listener)

    def removeEventListener(self, type: str, listener: Listener) -> None:
        listeners = self._listeners.get(type, [])
        if listener in listeners:
            listeners.remove(listener)

    def hasListeners(self, type: str) -> bool:
        return bool(self._listeners.get(type))

    def dispatchEvent(self, event: Any) -> bool:
        """Run the listeners of ``event.type``; True if there was at least one."""
        if getattr(event, "target", None) is None:
            event.target = self
        listeners = list(self._listeners.get(event.type, ()))
        for listener in listeners:
            listener(event)
        return bool(listeners)
