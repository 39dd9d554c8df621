"""Render target storage: the planes a draw or clear writes (colour, depth, stencil) and their formats.

Two colour layouts exist. The default framebuffer keeps the panel's own plane ``color565`` (H, W) uint16,
row 0 = the panel's top row = window y H-1 (``flip_y``), so the bytes sent to the display are the array
itself. Framebuffer-object attachments (texture levels, renderbuffers) are ``color8`` (H, W, 4) uint8 RGBA
images, row 0 = window y 0 (as GL stores images); their format's bit depths (``bits`` = r, g, b, a:
8888, 8880, 5650, 4444, 5551) decide the quantisation on write, and values are stored expanded to 8 bits
by bit replication, so reading one needs no format knowledge (a channel with no bits reads 0, alpha 255).
``depth`` (H, W) uint16 and ``stencil`` (H, W) uint8 are in the same row order as the colour, or absent.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from tinygl.core import multisample
from tinygl.core.state import RenderState

# ColorImage bit depths of WebGL 1's colour-renderable and texture formats (r, g, b, a).
BITS_RGBA8 = (8, 8, 8, 8)
BITS_RGB8 = (8, 8, 8, 0)
BITS_RGB565 = (5, 6, 5, 0)
BITS_RGBA4 = (4, 4, 4, 4)
BITS_RGB5_A1 = (5, 5, 5, 1)

# Layout of the int64 info array in kernel_args.
INFO_WIDTH, INFO_HEIGHT, INFO_FLIP_Y, INFO_HAS_565, INFO_HAS_8 = 0, 1, 2, 3, 4
INFO_BITS = 5  # 5..8: r, g, b, a bits of the colour (565 panel: 5, 6, 5, 0; no colour: 0, 0, 0, 0)
INFO_HAS_DEPTH, INFO_HAS_STENCIL = 9, 10
INFO_SIZE = 11

_NO_565 = np.zeros((0, 0), np.uint16)
_NO_8 = np.zeros((0, 0, 4), np.uint8)
_NO_DEPTH = np.zeros((0, 0), np.uint16)
_NO_STENCIL = np.zeros((0, 0), np.uint8)


class ColorImage:
    """An RGBA image of a colour format: ``data`` (H, W, 4) uint8, row 0 = window/texture y 0.

    The storage of one colour renderbuffer, and the interface of a texture level: ``bits`` (r, g, b, a) says
    how many bits each channel keeps; every stored value is already expanded to 8 bits (bit replication), a
    channel without bits holds 0 (alpha: 255). RenderTarget reads only width, height, bits and data, so any
    object with those four (a texture level) can be rendered into.
    """

    def __init__(self, width: int, height: int, bits: tuple[int, int, int, int] = BITS_RGBA8,
                 data: np.ndarray | None = None) -> None:
        self.width, self.height = int(width), int(height)
        self.bits = tuple(int(b) for b in bits)
        if data is None:
            data = np.zeros((self.height, self.width, 4), np.uint8)
            if self.bits[3] == 0:
                data[..., 3] = 255
        if data.shape != (self.height, self.width, 4) or data.dtype != np.uint8:
            raise ValueError(f"data must be ({self.height}, {self.width}, 4) uint8, got {data.shape} {data.dtype}")
        self.data = data


class RenderTarget:
    """The planes one draw writes: a colour (panel ``color565`` or image ``color8``, or none), depth, stencil.

    Absent planes are empty arrays (shape (0, 0...)), so kernels always receive the same argument types.
    A target is single-sampled (``samples`` 0): a draw writes it in one pass and it needs no resolve.
    """

    samples = 0

    def __init__(self, width: int, height: int, *, color565: np.ndarray | None = None,
                 color8: "ColorImage | None" = None, depth: np.ndarray | None = None,
                 stencil: np.ndarray | None = None, flip_y: bool = False) -> None:
        self.width, self.height = int(width), int(height)
        if color565 is not None and color8 is not None:
            raise ValueError("a render target has one colour plane")
        shape = (self.height, self.width)
        for name, plane, dtype in (("color565", color565, np.uint16), ("depth", depth, np.uint16),
                                   ("stencil", stencil, np.uint8)):
            if plane is not None and (plane.shape != shape or plane.dtype != dtype):
                raise ValueError(f"{name} must be {shape} {np.dtype(dtype).name}, got {plane.shape} {plane.dtype}")
        if color8 is not None and (color8.width, color8.height) != (self.width, self.height):
            raise ValueError("colour image size differs from the target's")
        self.color565 = _NO_565 if color565 is None else color565
        self.image = color8
        self.color8 = _NO_8 if color8 is None else color8.data
        self.depth = _NO_DEPTH if depth is None else depth
        self.stencil = _NO_STENCIL if stencil is None else stencil
        self.flip_y = bool(flip_y)

    @property
    def color(self) -> np.ndarray:
        """The colour plane: (H, W) uint16 RGB565 for the panel, (H, W, 4) uint8 for an image (empty if none)."""
        return self.color565 if self.color565.size else self.color8

    @property
    def bits(self) -> tuple[int, int, int, int]:
        """Colour bits per channel (r, g, b, a); all 0 without a colour plane."""
        if self.color565.size:
            return BITS_RGB565
        return self.image.bits if self.image is not None else (0, 0, 0, 0)

    @property
    def has_depth(self) -> bool:
        return self.depth.size > 0

    @property
    def has_stencil(self) -> bool:
        return self.stencil.size > 0

    def passes(self, state: RenderState, coverage: bool = True) -> list[tuple["RenderTarget", RenderState]]:
        """The (target, state) pairs one draw (or, ``coverage`` False, one clear) runs: this target, once."""
        return [(self, state)]

    def resolve(self) -> None:
        """Bring the colour plane up to date before it is read (nothing to do: single-sampled)."""

    def row_of(self, y: np.ndarray | int):
        """Array row of window row y."""
        return self.height - 1 - y if self.flip_y else y


def kernel_args(target: RenderTarget) -> tuple:
    """(color565, color8, depth, stencil, info): what every numba kernel that writes a target receives.

    ``info`` is int64 [width, height, flip_y, has 565 plane, has 8-bit image, r, g, b, a bits, has depth,
    has stencil] (indices INFO_*).
    """
    info = np.zeros(INFO_SIZE, np.int64)
    info[INFO_WIDTH], info[INFO_HEIGHT], info[INFO_FLIP_Y] = target.width, target.height, target.flip_y
    info[INFO_HAS_565], info[INFO_HAS_8] = target.color565.size > 0, target.color8.size > 0
    info[INFO_BITS:INFO_BITS + 4] = target.bits
    info[INFO_HAS_DEPTH], info[INFO_HAS_STENCIL] = target.has_depth, target.has_stencil
    return target.color565, target.color8, target.depth, target.stencil, info


class Framebuffer(RenderTarget):
    """The default framebuffer: the RGB565 panel plane (black), DEPTH_COMPONENT16 (cleared to 1.0) and, when
    asked for, STENCIL_INDEX8 (0); rows top-down (row 0 = the panel's top = window y height-1).

    ``antialias=True``: four samples per pixel (tinygl.core.multisample), each a Framebuffer of its own in
    ``sample_targets``; draws and clears write the samples (``passes``) and the panel plane holds their
    resolve, brought up to date by ``resolve()`` before anything reads it. The depth and stencil planes
    reported as this framebuffer's are sample 0's (for queries; every write goes through ``passes``).
    """

    def __init__(self, width: int, height: int, stencil: bool = False, antialias: bool = False) -> None:
        shape = (int(height), int(width))
        self.sample_targets = [Framebuffer(width, height, stencil) for _ in multisample.SAMPLE_OFFSETS] \
            if antialias else []
        if antialias:
            depth, stencil_plane = self.sample_targets[0].depth, self.sample_targets[0].stencil if stencil else None
        else:
            depth = np.full(shape, 0xFFFF, np.uint16)
            stencil_plane = np.zeros(shape, np.uint8) if stencil else None
        super().__init__(width, height, color565=np.zeros(shape, np.uint16), depth=depth, stencil=stencil_plane,
                         flip_y=True)
        self.samples = len(self.sample_targets)
        self._unresolved = False

    def passes(self, state: RenderState, coverage: bool = True) -> list[tuple[RenderTarget, RenderState]]:
        """Single-sampled: this framebuffer once. Antialiased: each sample a draw may cover (SAMPLE_COVERAGE, when
        ``coverage``) with the state moved to that sample (``sample_offset``); a clear (``coverage`` False)
        writes every sample."""
        if not self.sample_targets:
            return super().passes(state, coverage)
        self._unresolved = True
        mask = multisample.coverage_mask(coverage and state.sample_coverage, state.sample_coverage_value,
                                         state.sample_coverage_invert)
        return [(target, replace(state, sample_offset=offset))
                for target, offset, on in zip(self.sample_targets, multisample.SAMPLE_OFFSETS, mask) if on]

    def resolve(self) -> None:
        """Antialiased: the panel plane becomes the box filter of the samples, if they changed since the last
        resolve."""
        if self._unresolved:
            multisample.resolve_565([t.color565 for t in self.sample_targets], self.color565)
            self._unresolved = False
