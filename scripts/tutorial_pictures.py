"""Draw docs/tutorial.md's pictures from the tutorial's own commands.

Every line of every ```sh block of the tutorial is run, in order, in an empty folder, as a
reader would type it (``aohm`` is this Python's ``python -m aohm``); each picture the page shows
as ``![...](tutorial/NAME)`` must be a file NAME those commands wrote. With no argument the
pictures are copied into docs/tutorial/ (run it after a change to the program that shows in
them, e.g. better inbetweens); ``--check`` only draws them in a temporary folder.
tests/docs/test_tutorial.py runs the same code, so CI draws every picture on every run.

The window's pictures need a display: on a machine without a screen run this under
``xvfb-run -a``.
"""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TUTORIAL = ROOT / "docs" / "tutorial.md"
PICTURES = ROOT / "docs" / "tutorial"


def commands(text: str) -> list[str]:
    """The shell lines of the page's ```sh blocks, in order."""
    blocks = re.findall(r"^```sh\n(.*?)^```", text, flags=re.M | re.S)
    return [
        line.strip()
        for block in blocks
        for line in block.splitlines()
        if line.strip() and not line.strip().startswith("#")
    ]


def pictures(text: str) -> list[str]:
    """The file names of the pictures the page shows from docs/tutorial/."""
    return re.findall(r"!\[[^\]]*\]\(tutorial/([^)]+)\)", text)


def run(folder: Path, text: str | None = None, timeout: float = 300) -> list[subprocess.CompletedProcess]:
    """Run the tutorial's commands in ``folder``; stops at the first that fails (RuntimeError
    with the line, its status and its stderr)."""
    text = TUTORIAL.read_text(encoding="utf-8") if text is None else text
    done = []
    for line in commands(text):
        words = shlex.split(line)
        if words[0] != "aohm":
            raise RuntimeError(f"{line!r}: the tutorial's commands are aohm commands")
        r = subprocess.run(
            [sys.executable, "-m", "aohm", *words[1:]], cwd=folder, capture_output=True, text=True, timeout=timeout
        )
        if r.returncode != 0:
            raise RuntimeError(f"{line!r} exited {r.returncode}:\n{r.stderr}")
        done.append(r)
    return done


def main(argv: list[str]) -> int:
    text = TUTORIAL.read_text(encoding="utf-8")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        try:
            run(folder, text)
        except RuntimeError as e:
            print(f"tutorial_pictures: {e}", file=sys.stderr)
            return 1
        missing = [name for name in pictures(text) if not (folder / name).is_file()]
        if missing:
            print(f"tutorial_pictures: no command of the tutorial draws {', '.join(missing)}", file=sys.stderr)
            return 1
        if "--check" not in argv:
            PICTURES.mkdir(exist_ok=True)
            for name in pictures(text):
                shutil.copyfile(folder / name, PICTURES / name)
                print(f"wrote {PICTURES.relative_to(ROOT) / name}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
