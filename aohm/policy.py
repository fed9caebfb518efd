"""The program's policies, in one place every layer reads (docs/architecture.md, "Policies").

A policy is a decision that more than one room of the program must take the same way: how much
a reader takes on before it refuses, what counts as a contact, what a missing file is called.
Each is written here once, by one name, and the model, the file formats, the inbetweener, the
editor and the command line import it from here; nothing else restates the number or the
wording. (Like ``aohm.errors``, this module imports nothing of the program's, so the lowest
room, the model, can read it.)

**Budgets** (docs/formats.md, "Limits"). A hostile or broken file must end in a message,
never in a hang or an exhausted memory, so every count, list and nesting a reader meets has a
ceiling, checked before the work it would cost. The ceilings are far above anything a figure, a
film or a capture needs; each refusal names its limit.

**Tolerances.** The ones a person sets (the film's contact tolerance, ``aohm interpolate
--contact-tolerance``, ``aohm check --tolerance``) have their default here; the numerical
guards inside one formula stay beside it.

**Messages** said the same way by every reader: a missing file.

Format versions are not here: each format's version is written once, in its header
declaration (``aohm.io.header.Header``: the film's ``FILM_HEADER``, the figure's, the path
file's, ...), beside the upgrade steps from every older version; the inbetweener's version is
``aohm.model.gaps.INBETWEENER``, beside the settings it reads.
"""

from __future__ import annotations

from pathlib import Path

from aohm.errors import AohmError

# --- budgets ------------------------------------------------------------------------------
#: Bytes read from one file, counted while reading (stat() says 0 for /dev/zero and pipes).
MAX_FILE_BYTES = 2 * 1024**3
#: Digits of any count in a file (frames, joints, channels, frame numbers). Python refuses to
#: convert more than 4300 digits; 15 digits is already 10^15 frames.
MAX_COUNT_DIGITS = 15
#: Joints in one figure (a figure file, an embedded figure, a BVH hierarchy). Captures have
#: tens to a few hundred.
MAX_JOINTS = 10_000
#: Depth of the joint tree (root = 1) and of BVH block nesting. A human figure is about 10 deep,
#: a hand capture about 25.
MAX_NESTING_DEPTH = 1_000
#: Vertices of one spherical limit polygon: the self-crossing check is quadratic, and a joint
#: limit boundary needs tens of vertices, not thousands.
MAX_POLYGON_VERTICES = 500
#: Primitive operations one menu command runs, calls expanded (a command calling another twice,
#: 30 levels deep, would run 2^30); and the menu commands one file may define.
MAX_MENU_OPERATIONS = 100_000
MAX_MENU_COMMANDS = 10_000
#: World coordinates (cm) a body translation or a joint position may reach. Beyond 10^12 cm a
#: double cannot hold a tenth of a millimetre, and sums of huge offsets overflow to infinity.
MAX_COORDINATE = 1e12
#: Joint angles an edit may set (degrees; a hundred turns): interpolating from 1e308° overflows.
MAX_ANGLE = 36_000.0
#: Frames per second a film, a capture or a raster film may have: above 10 000 fps no capture
#: exists; below a frame every 1 000 s, 1/fps (a BVH's Frame Time) soon stops being a number
#: (a film of 4.9e-324 fps was read, and written as 'Frame Time: inf').
MAX_FPS = 10_000.0
MIN_FPS = 1e-3
#: Memory one interpolation may use for its result and temporaries, checked before anything is
#: allocated (measured here: the peak resident size of ``aohm interpolate films/walk.film -n 14000``,
#: 224 017 frames of 18 joints with stage 2 and the save, was 1.31 GB, about 275 bytes per frame
#: and joint above the program's own 0.2 GB).
INTERPOLATION_MEMORY_BYTES = 1024**3
INTERPOLATION_BYTES_PER_JOINT_FRAME = 300

# --- tolerances -----------------------------------------------------------------------------
#: Hands and feet closer than this (cm) at both keys of a gap are held by stage 2 (thesis section
#: 3.2.3; a film keeps its own value as a setting, ``aohm.model.gaps.Inbetweening.contact``).
CONTACT_TOLERANCE = 1.0

# --- messages -------------------------------------------------------------------------------
#: The one wording for a file that is not there, after its path: 'PATH: no such file'.
NO_SUCH_FILE = "no such file"


def existing(path):
    """``path`` itself (or None), or the one message every subcommand and the editor give for a
    file that is not there: 'PATH: no such file'. A name the system refuses (too long, ...) is a
    message too, not a traceback."""
    try:
        found = path is None or Path(path).exists()
    except OSError as e:
        raise AohmError(f"{path}: {e.strerror or e}") from None
    if not found:
        raise AohmError(f"{path}: {NO_SUCH_FILE}")
    return path
