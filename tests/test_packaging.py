"""What an installed copy carries: every package, and data/ and films/ as package data."""

import tomllib
from pathlib import Path

import aohm

ROOT = Path(__file__).resolve().parents[1]
CONFIG = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]


def test_every_package_of_the_source_is_in_the_wheel():
    # the packages are listed (data/ and films/ are mapped in), so a new one must be added there
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "aohm").rglob("__init__.py")}
    assert found <= set(CONFIG["packages"]), f"add to pyproject.toml: {sorted(found - set(CONFIG['packages']))}"


def test_data_and_films_are_mapped_into_the_package_with_every_file():
    for package, folder in (("aohm.data", "data"), ("aohm.films", "films")):
        assert CONFIG["package-dir"][package] == folder and package in CONFIG["packages"]
        patterns = CONFIG["package-data"][package]
        shipped = {p.name for pat in patterns for p in (ROOT / folder).glob(pat)}
        assert shipped == {p.name for p in (ROOT / folder).iterdir() if p.is_file()}


def test_a_source_checkout_reads_the_top_level_folders():
    assert aohm.DATA_DIR == ROOT / "data" and aohm.FILMS_DIR == ROOT / "films"
    assert (aohm.DATA_DIR / "joint.file").is_file() and (aohm.FILMS_DIR / "wave.film").is_file()


def test_an_installed_copy_reads_its_package_data(tmp_path):
    # the layout a wheel installs: aohm/data inside the package, no top-level data/ beside it
    import shutil
    import subprocess
    import sys

    site = tmp_path / "site"
    shutil.copytree(ROOT / "aohm", site / "aohm", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(ROOT / "data", site / "aohm" / "data")
    shutil.copytree(ROOT / "films", site / "aohm" / "films")
    r = subprocess.run([sys.executable, "-c", "import aohm; print(aohm.DATA_DIR); print(aohm.demo_film('wave'))"],
                       capture_output=True, text=True, cwd=tmp_path, env={"PYTHONPATH": str(site), "PATH": ""})
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == [str(site / "aohm" / "data"), str(site / "aohm" / "films" / "wave.film")]


def test_the_plain_set_up_installs_what_the_readme_s_screenless_line_needs():
    import re
    import shlex

    readme = (ROOT / "README.md").read_text()
    setup = readme.split("## Set up", 1)[1].split("\n## ", 1)[0]
    commands = [line[4:] for line in setup.splitlines() if re.match(r"    \S", line)]
    assert commands[0].startswith("sh scripts/install.sh &&") and commands[1].startswith("sh scripts/install.sh --test")
    screenless = shlex.split(commands[2])
    assert screenless[0] == "xvfb-run"
    script = (ROOT / "scripts" / "install.sh").read_text()
    plain = re.search(r'^pkgs="([^"]*)"', script, re.M).group(1).split()   # installed with or without --test
    assert {"xvfb", "xauth"} <= set(plain)
