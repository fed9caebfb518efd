"""Streams, not slurps: a reader looks at the first bytes and the size before
it reads the rest, so a 1.9 GB sparse file of NUL bytes is refused after one piece, not read
whole (a MemoryError under a 2 GiB limit, 6.2 s and 3.9 GB without)."""

from __future__ import annotations

import os

import pytest

from aohm.cli import main
from aohm.errors import FormatError
from aohm import policy
from aohm.io import text


def _sparse(path, size: int, head: bytes = b"") -> None:
    with open(path, "wb") as f:
        f.write(head)
        f.truncate(size)  # a hole: no disk space, no time


@pytest.fixture
def bytes_read(monkeypatch):
    seen = []
    real = os.read

    def counting(fd, n):
        data = real(fd, n)
        seen.append(len(data))
        return data

    monkeypatch.setattr(text.os, "read", counting)
    return seen


@pytest.mark.parametrize("suffix", [".film", ".bvh", ".file", ".path"])
def test_a_huge_sparse_file_of_nul_bytes_is_refused_after_its_first_piece(tmp_path, suffix, bytes_read):
    big = tmp_path / f"zeros{suffix}"
    _sparse(big, 1900 * 1024**2)
    with pytest.raises(FormatError, match="binary data"):
        text.read_text(big)
    assert sum(bytes_read) <= 1 << 20


def test_binary_data_after_a_text_header_is_refused_early_too(tmp_path, bytes_read):
    big = tmp_path / "head.film"
    _sparse(big, 1900 * 1024**2, b"AOHM-FILM 2\nfps 25\n")
    with pytest.raises(FormatError, match="binary data"):
        text.read_text(big)
    assert sum(bytes_read) <= 1 << 20


def test_a_file_larger_than_the_budget_is_refused_before_a_byte_is_read(tmp_path, bytes_read):
    big = tmp_path / "big.film"
    _sparse(big, policy.MAX_FILE_BYTES + 1, b"AOHM-FILM 2\n")
    with pytest.raises(FormatError, match="more than"):
        text.read_text(big)
    assert bytes_read == []


def test_the_command_line_refuses_the_sparse_nul_film_in_one_line(tmp_path, capsys, bytes_read):
    big = tmp_path / "zeros.film"
    _sparse(big, 1900 * 1024**2)
    assert main(["info", str(big)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "binary data" in err and sum(bytes_read) <= 1 << 20


@pytest.mark.parametrize(
    "suffix,loader",
    [
        (".film", "aohm.io.film:load_film"),
        (".file", "aohm.io.figure:load_skeleton"),
        (".path", "aohm.io.path_file:load_paths"),
    ],
)
def test_a_huge_text_file_without_the_header_is_refused_after_its_first_piece(tmp_path, bytes_read, suffix, loader):
    import importlib

    module, name = loader.split(":")
    big = tmp_path / ("joint.file" if suffix == ".file" else f"junk{suffix}")
    with open(big, "wb") as f:
        f.write(b"this is no header\n" + b"x" * 100 + b"\n")
        f.truncate(1900 * 1024**2)
    with open(big, "r+b") as f:  # text all the way (no NUL in the first piece): only the header tells
        f.seek(0)
        f.write(b"this is no header\n" + b"y " * 600_000)
    read = getattr(importlib.import_module(module), name)
    with pytest.raises(FormatError) as e:
        read(big)
    assert e.value.line == 1 and sum(bytes_read) <= 1 << 20
