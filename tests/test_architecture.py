"""The layering of docs/architecture.md holds: lint-imports keeps every contract in
pyproject.toml — the Qt-free core, io over the model only, the model at the bottom, and the
whole order of the rooms (a ``layers`` contract)."""

import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CONTRACTS = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]["contracts"]


def test_import_linter_keeps_every_contract():
    # this interpreter's own first (a venv used without activating it), then the PATH's
    own = Path(sys.executable).with_name("lint-imports")
    exe = str(own) if own.exists() else shutil.which("lint-imports") or str(own)
    r = subprocess.run([exe, str(ROOT / "pyproject.toml")], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    kept = re.search(r"Contracts: (\d+) kept, (\d+) broken", r.stdout)
    assert kept, r.stdout
    assert (int(kept[1]), int(kept[2])) == (len(CONTRACTS), 0), r.stdout


def test_the_layers_contract_orders_every_room_of_the_package():
    layers = [c for c in CONTRACTS if c["type"] == "layers"]
    assert len(layers) == 1
    named = {m.strip() for layer in layers[0]["layers"] for m in layer.split("|")}
    rooms = {f"aohm.{p.name}" for p in (ROOT / "aohm").iterdir() if (p / "__init__.py").exists()}
    assert named == rooms, f"rooms without a layer: {sorted(rooms - named)}; unknown: {sorted(named - rooms)}"
    order = [layer.split("|")[0].strip() for layer in layers[0]["layers"]]
    assert order[0] == "aohm.cli" and order[-1] == "aohm.model"
