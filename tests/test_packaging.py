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
    r = subprocess.run(
        [sys.executable, "-c", "import aohm; print(aohm.DATA_DIR); print(aohm.demo_film('wave'))"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env={"PYTHONPATH": str(site), "PATH": ""},
    )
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
    plain = re.search(r'^pkgs="([^"]*)"', script, re.M).group(1).split()  # installed with or without --test
    assert {"xvfb", "xauth"} <= set(plain)


def test_the_licence_is_said_once_and_the_metadata_agrees():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
    assert project["license"] == {"text": "MIT"} and "License :: OSI Approved :: MIT License" in project["classifiers"]


def test_every_capture_carried_has_its_source_and_licence_beside_it():
    notice = (ROOT / "tests" / "data" / "bvh" / "NOTICE.md").read_text()
    third_party = (ROOT / "NOTICE.md").read_text()
    captures = sorted((ROOT / "tests" / "data" / "bvh").glob("*.bvh"))
    assert len(captures) == 4
    for capture in captures:
        row = next(line for line in notice.splitlines() if line.startswith(f"| {capture.name} |"))
        licence = row.split("`licenses/")[1].split("`")[0]
        assert (capture.parent / "licenses" / licence).read_text().startswith("MIT License"), capture.name
        assert capture.name in third_party
    # the packaged demo is a byte-for-byte copy, with the same notice beside it
    demo = ROOT / "films" / "capture.bvh"
    assert demo.read_bytes() == (ROOT / "tests" / "data" / "bvh" / "mocapbank_19joints.bvh").read_bytes()
    assert (ROOT / "films" / "capture-LICENSE.txt").read_text() == (
        ROOT / "tests" / "data" / "bvh" / "licenses" / "bvh-python-LICENSE.txt"
    ).read_text()
    assert aohm.demo_film("capture") == aohm.FILMS_DIR / "capture.bvh"
