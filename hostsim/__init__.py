"""hostsim: the hardware, simulated — panel and touch chips at their buses, MicroPython stand-ins that run
the unmodified firmware, a link with a bandwidth model and faults, capture and a viewer.

Entry points: ``hostsim.board.SimBoard`` (a board from firmware/boards/*.py with its firmware loaded),
``hostsim.link.SimLink`` (the host's transport to it), ``python -m tinygl.hostsim`` (serve a board on a
socket or pty). See docs/hostsim.md.
"""
