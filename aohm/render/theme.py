"""Colours, chosen to stay readable on the dark and the light background alike."""

from __future__ import annotations

from dataclasses import dataclass

RGBA = tuple[float, float, float, float]


@dataclass(frozen=True)
class Theme:
    background: tuple[float, float, float]
    figure: RGBA
    joint: RGBA
    selected: RGBA
    grid: RGBA
    grid_axis: RGBA
    axes: tuple[RGBA, RGBA, RGBA]
    onion_key: RGBA
    onion_inbetween: RGBA
    path: RGBA
    path_key: RGBA
    feasible: RGBA
    blocked: RGBA
    swivel_spoke: RGBA
    cursor: RGBA
    cursor_plane: RGBA
    label: RGBA
    divider: RGBA
    #: onion-skin ghosts before and after the current frame (as animation tools tint them)
    onion_before: RGBA = (1.00, 0.45, 0.30, 1.0)
    onion_after: RGBA = (0.30, 0.85, 0.55, 1.0)


DARK = Theme(
    background=(0.12, 0.13, 0.15),
    figure=(0.88, 0.90, 0.94, 1.0),
    joint=(1.00, 0.76, 0.20, 1.0),
    selected=(1.00, 0.30, 0.25, 1.0),
    grid=(0.30, 0.32, 0.36, 1.0),
    grid_axis=(0.45, 0.47, 0.52, 1.0),
    axes=((0.95, 0.30, 0.30, 1.0), (0.35, 0.85, 0.35, 1.0), (0.35, 0.55, 1.00, 1.0)),
    onion_key=(0.40, 0.70, 1.00, 1.0),
    onion_inbetween=(0.75, 0.75, 0.78, 1.0),
    path=(0.30, 0.90, 0.65, 1.0),
    path_key=(1.00, 0.95, 0.40, 1.0),
    feasible=(0.25, 0.90, 0.35, 1.0),
    blocked=(1.00, 0.30, 0.30, 1.0),
    swivel_spoke=(0.70, 0.70, 0.70, 0.6),
    cursor=(1.00, 0.85, 0.10, 1.0),
    cursor_plane=(1.00, 0.85, 0.10, 0.45),
    label=(0.80, 0.82, 0.86, 1.0),
    divider=(0.35, 0.37, 0.42, 1.0),
)

LIGHT = Theme(
    background=(0.96, 0.96, 0.94),
    figure=(0.12, 0.14, 0.20, 1.0),
    joint=(0.85, 0.45, 0.00, 1.0),
    selected=(0.85, 0.10, 0.10, 1.0),
    grid=(0.80, 0.80, 0.80, 1.0),
    grid_axis=(0.62, 0.62, 0.62, 1.0),
    axes=((0.85, 0.15, 0.15, 1.0), (0.10, 0.60, 0.10, 1.0), (0.15, 0.30, 0.90, 1.0)),
    onion_key=(0.10, 0.40, 0.85, 1.0),
    onion_inbetween=(0.45, 0.45, 0.50, 1.0),
    path=(0.00, 0.55, 0.40, 1.0),
    path_key=(0.75, 0.35, 0.00, 1.0),
    feasible=(0.05, 0.65, 0.15, 1.0),
    blocked=(0.85, 0.10, 0.10, 1.0),
    swivel_spoke=(0.45, 0.45, 0.45, 0.6),
    cursor=(0.80, 0.50, 0.00, 1.0),
    cursor_plane=(0.80, 0.50, 0.00, 0.45),
    label=(0.25, 0.27, 0.30, 1.0),
    divider=(0.70, 0.70, 0.70, 1.0),
    onion_before=(0.80, 0.25, 0.10, 1.0),
    onion_after=(0.05, 0.55, 0.30, 1.0),
)

THEMES = {"dark": DARK, "light": LIGHT}
