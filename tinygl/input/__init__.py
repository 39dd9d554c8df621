"""Input: wire events from any display, the DOM-style events the book's listeners receive, the
logical devices and input modes of book 3.4, and touch calibration."""
from tinygl.input.devices import (
    Choice,
    EventQueue,
    Locator,
    LogicalDevice,
    Pick,
    Stroke,
    String,
    Valuator,
    request,
    sample,
)
from tinygl.input.events import Event, EventKind
from tinygl.input.model import InputEvent, clip_coordinates
from tinygl.input.target import EventTarget
from tinygl.input.translate import Translator

__all__ = ["Event", "EventKind", "InputEvent", "EventTarget", "Translator", "clip_coordinates",
           "LogicalDevice", "Locator", "Pick", "Choice", "Valuator", "Stroke", "String",
           "EventQueue", "request", "sample"]
