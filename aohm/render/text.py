"""View names and captions drawn by the GL renderer itself, on screen and off screen alike.

No font file is assumed: the glyphs come from Pillow's built-in default font (embedded in the
library; Pillow arrives with imageio), rasterised once into an alpha atlas. Text is then
ordinary textured quads in pixel coordinates.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from PIL import Image, ImageDraw, ImageFont

FIRST, LAST = 32, 126


class GlyphAtlas:
    """Alpha image (H, W) uint8 of printable ASCII in one row of equal cells, with advances."""

    def __init__(self, size: int = 13):
        try:
            font = ImageFont.load_default(size=size)
        except TypeError:  # older Pillow: the fixed bitmap font
            font = ImageFont.load_default()
        chars = [chr(c) for c in range(FIRST, LAST + 1)]
        boxes = [font.getbbox(c) for c in chars]
        top = min(b[1] for b in boxes)
        bottom = max(b[3] for b in boxes)
        self.cell_w = max(max(b[2] for b in boxes), 1) + 2
        self.cell_h = bottom - top + 2
        img = Image.new("L", (self.cell_w * len(chars), self.cell_h), 0)
        draw = ImageDraw.Draw(img)
        for k, c in enumerate(chars):
            draw.text((k * self.cell_w + 1, 1 - top), c, fill=255, font=font)
        # a solid block at the right end gives dividers and backgrounds their texels
        glyphs = np.asarray(img, np.uint8)
        self.image = np.concatenate([glyphs, np.full((self.cell_h, 4), 255, np.uint8)], axis=1)
        self._cache: dict = {}
        self.solid_uv = ((glyphs.shape[1] + 2) / self.image.shape[1], 0.5)
        try:
            self.advances = np.array([font.getlength(c) for c in chars], np.float32)
        except AttributeError:
            self.advances = np.array([b[2] for b in boxes], np.float32) + 1

    def width(self, text: str) -> float:
        return float(sum(self.advances[self._code(c)] for c in text))

    def _code(self, ch: str) -> int:
        o = ord(ch)
        return o - FIRST if FIRST <= o <= LAST else ord("?") - FIRST

    def quads(self, text: str, x: float, y: float, colour) -> np.ndarray:
        key = (text, float(x), float(y), tuple(colour))
        hit = self._cache.get(key)
        if hit is None:
            if len(self._cache) > 256:
                self._cache.clear()
            hit = self._cache[key] = self._quads(text, x, y, colour)
        return hit

    def _quads(self, text: str, x: float, y: float, colour) -> np.ndarray:
        """Two triangles per character, (N·6, 8) float32 rows of (x, y, u, v, r, g, b, a) in
        pixels from the top-left; (x, y) is the top-left of the text."""
        h, w = self.image.shape
        rows = []
        cx = float(x)
        for ch in text:
            k = self._code(ch)
            u0, u1 = k * self.cell_w / w, (k + 1) * self.cell_w / w
            x0, x1, y0, y1 = cx, cx + self.cell_w, float(y), float(y) + self.cell_h
            for px, py, u, v in (
                (x0, y0, u0, 0),
                (x1, y0, u1, 0),
                (x1, y1, u1, 1),
                (x0, y0, u0, 0),
                (x1, y1, u1, 1),
                (x0, y1, u0, 1),
            ):
                rows.append((px, py, u, v, *colour))
            cx += float(self.advances[k])
        return np.asarray(rows, np.float32).reshape(-1, 8)


@lru_cache(maxsize=4)
def glyph_atlas(size: int = 13) -> GlyphAtlas | None:
    """The shared atlas, or None when Pillow cannot draw text (labels are then left out)."""
    try:
        return GlyphAtlas(size)
    except Exception:
        return None
