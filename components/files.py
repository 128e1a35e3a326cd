"""Reading a user's text file with limits set before the work starts: a regular file only (never a
device such as /dev/zero, a FIFO that blocks, or a directory), at most a given size, UTF-8 with the
line of any undecodable byte named; and quoting a line of it in an error only as a short, escaped
excerpt (a message must not echo a file's contents)."""
from __future__ import annotations

import os
import stat
from pathlib import Path

MAX_TEXT_BYTES = 5 * 1024 * 1024  # an aircraft file, an airfoil or a polar table is a few kB; 5 MB is ample
EXCERPT = 40  # characters of a line quoted in a message


class TextFileError(ValueError):
    """A file that cannot be read as a text input: the message names the file and the reason."""


def read_text(path: Path | str, what: str = "file", limit: int = MAX_TEXT_BYTES) -> str:
    """The UTF-8 text of a regular file of at most `limit` bytes; TextFileError otherwise, naming the
    file, the kind of input (`what`) and the reason."""
    path = Path(path)
    try:
        info = os.stat(path)  # follows a symlink to what it names, which must itself be a regular file
    except FileNotFoundError:
        raise TextFileError(f"{what} '{path}': not found") from None
    except OSError as exc:
        raise TextFileError(f"{what} '{path}': cannot read: {exc.strerror}") from None
    if not stat.S_ISREG(info.st_mode):
        kind = "a directory" if stat.S_ISDIR(info.st_mode) else "not a regular file (a device, FIFO or socket)"
        raise TextFileError(f"{what} '{path}': {kind}")
    if info.st_size > limit:
        raise TextFileError(f"{what} '{path}': {info.st_size / 1e6:.1f} MB, over the {limit / 1e6:.0f} MB limit for this kind of file")
    try:
        with open(path, "rb") as handle:
            data = handle.read(limit + 1)
    except OSError as exc:
        raise TextFileError(f"{what} '{path}': cannot read: {exc.strerror}") from None
    if len(data) > limit:  # it grew while being read
        raise TextFileError(f"{what} '{path}': over the {limit / 1e6:.0f} MB limit for this kind of file")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise TextFileError(f"{what} '{path}': line {line}: byte 0x{data[exc.start]:02x} is not UTF-8 text "
                            "(save the file as UTF-8)") from None


def excerpt(line: str) -> str:
    """A line as it may appear in a message: at most EXCERPT characters, non-printable ones escaped."""
    text = line.strip()
    short = text[:EXCERPT] + ("..." if len(text) > EXCERPT else "")
    return short.encode("unicode_escape").decode("ascii")
