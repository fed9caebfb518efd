"""No number goes bad in silence on the command line.

A computation that overflows or divides by zero makes numpy print a RuntimeWarning and carry
on with infinity or NaN: the sweep found ``aohm convert`` exiting 0 with numpy's overflow
warnings and a film holding ``nan``. Every subcommand runs with numpy's floating-point
errors raised and RuntimeWarnings made errors; the CLI turns either into one line and exit
status 2 (a save is atomic, so a file the command was writing keeps its old content). Code
that means to compute an infinity says so with ``np.errstate``, which still applies inside.
"""

from __future__ import annotations

import warnings
from contextlib import contextmanager

import numpy as np

from aohm.errors import AohmError


class NotFinite(AohmError):
    """A computation gave no finite number (an overflow, 0/0): said, never written."""


@contextmanager
def no_silent_numbers():
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            with np.errstate(over="raise", invalid="raise", divide="raise"):
                yield
    except (FloatingPointError, RuntimeWarning) as e:
        raise NotFinite(f"a computation gave no finite number ({e}); the command stopped there") from None
