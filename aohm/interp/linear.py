"""Stage 1 (thesis section 3.2.2, eq. 5): linear interpolation of every joint parameter.

k-th of n inbetweens = initial + k · (final − initial) / (n + 1), for θ, φ, ψ of every joint
and for the root translation — here u = k / (n + 1), possibly eased. One numpy expression
over all frames × joints × parameters.
"""

from __future__ import annotations

import numpy as np


def lerp_keys(key_values: np.ndarray, gap: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Values (F, ...) at each output frame from key values (K, ...) (eq. 5 / eq. 6)."""
    a = key_values[gap]
    b = key_values[gap + 1]
    w = u.reshape(u.shape + (1,) * (key_values.ndim - 1))
    return a + w * (b - a)
