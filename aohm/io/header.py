"""The first line of every versioned text format: 'MAGIC VERSION' (docs/formats.md).

Each format declares its header once, as a :class:`Header`: the magic word, the version this
program writes (``current``) and one upgrade step per older version. A reader

- accepts any version from 1 up to ``current`` and tells the parser which one it read, so the
  parser reads that version's layout;
- refuses a newer version (or a version that is no whole number) with one FormatError on the
  header's line that names both the version found and the one(s) this program reads;
- then runs :meth:`Header.upgrade` on what the parser made of the file, which applies the steps
  ``version → version + 1`` … ``current - 1 → current`` in turn.

What a step works on: **the parsed fields**, not the text. A format's parser reads the file of
the version it was given into whatever it builds before the model object (for the film, a dict
of header values and frame arrays); a step takes those fields and the file's path and returns
the fields as the next version has them. Steps on fields keep each format's fast bulk readers
(no rewriting of every line of a long film as text) and keep error line numbers those of the
file on disk. Example, the film's version 2 adding per-joint translations::

    def _translations_from_1(fields, path):      # version 1 → 2: fixed segment offsets
        frames, joints = fields["angles"].shape[:2]
        fields["translations"] = np.zeros((frames, joints, 3))
        return fields

    FILM_HEADER = Header("AOHM-FILM", 2, "film format", upgrades=(_translations_from_1,))

Writers always write ``current`` (``Header.line``): "read version N, write the newest".

The wording of the three refusals is per format (``empty``, ``wrong_magic``, ``wrong_version``
templates) because each format has said them its own way since version 1; the defaults are the
film's. Templates may use {header} ('MAGIC CURRENT'), {magic}, {found} (the first word),
{version} (the words after the magic, as one string), {version_or_none} (the same, or '(none)'),
{noun} and {reads} ('version 1' or 'versions 1 to N').
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from aohm.errors import FormatError

Step = Callable[[Any, Any], Any]


@dataclass(frozen=True)
class Header:
    magic: str
    current: int
    noun: str  # 'film format' → "unsupported film format version …"
    upgrades: tuple[Step, ...] = ()  # upgrades[k - 1] turns version k's fields into version k + 1's
    empty: str = "empty file: expected the header '{header}'"
    wrong_magic: str = "expected the header '{header}', found {found!r}"
    wrong_version: str = "unsupported {noun} version {version!r} (this program reads {reads})"

    def __post_init__(self):
        if self.current < 1 or len(self.upgrades) != self.current - 1:
            raise ValueError(
                f"{self.magic}: version {self.current} needs {self.current - 1} upgrade "
                f"steps (one per older version), {len(self.upgrades)} given"
            )

    @property
    def line(self) -> str:
        """The header line writers write: the current version."""
        return f"{self.magic} {self.current}"

    @property
    def reads(self) -> str:
        return f"version {self.current}" if self.current == 1 else f"versions 1 to {self.current}"

    def _say(self, template: str, words=()) -> str:
        version = " ".join(words[1:])
        return template.format(
            header=self.line,
            magic=self.magic,
            found=words[0] if words else "",
            version=version,
            version_or_none=version or "(none)",
            noun=self.noun,
            reads=self.reads,
        )

    def check(self, first: tuple[int, list[str]] | None, path, empty_line: int = 1) -> int:
        """The version of a file whose first content line is ``first`` = (line number, words),
        or None for a file without content (reported on ``empty_line``)."""
        if first is None:
            raise FormatError(path, empty_line, self._say(self.empty))
        n, words = first
        if words[0] != self.magic:
            raise FormatError(path, n, self._say(self.wrong_magic, words))
        # written the way writers write it ('01' was never a version)
        if len(words) != 2 or words[1] not in {str(v) for v in range(1, self.current + 1)}:
            raise FormatError(path, n, self._say(self.wrong_version, words))
        return int(words[1])

    def check_lines(self, lines: Iterable[tuple[int, list[str]]], path, empty_line: int = 1) -> int:
        """The version, from the first of content ``lines`` ((line number, words) pairs, as
        ``aohm.io.text.content_lines`` gives them)."""
        return self.check(next(iter(lines), None), path, empty_line)

    def upgrade(self, fields, version: int, path):
        """``fields`` parsed from a file of ``version``, brought to the current version."""
        for step in self.upgrades[version - 1 :]:
            fields = step(fields, path)
        return fields
