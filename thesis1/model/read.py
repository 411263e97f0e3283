"""A models file's bytes and text: what is read, how much, in which encoding.

:func:`read_models_bytes` refuses, without reading, what is not a regular file (a FIFO would
hang, ``/dev/zero`` never ends) and files beyond :data:`MAX_FILE_BYTES`; :func:`decode_models`
turns the bytes into text (UTF-8, a BOM skipped) or names the encoding it is not.  Each problem
is a :class:`~thesis1.model.errors.ModelError` naming the file.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from .errors import ModelError

__all__ = ["MAX_FILE_BYTES", "read_models_bytes", "decode_models", "read_models_text"]

#: The largest models file thesis1 reads (64 MiB; the bundled file is 4 kB).
MAX_FILE_BYTES = 64 * 2 ** 20


_KINDS = ((stat.S_ISFIFO, "a named pipe (FIFO)"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


def read_models_bytes(path: str | Path) -> bytes:
    """The bytes of a models file, read safely.

    Refused without reading: what is not a regular file (a FIFO would hang, ``/dev/zero``
    never ends) and files larger than :data:`MAX_FILE_BYTES`.  Raises :class:`ModelError`
    naming the file.
    """
    where = str(path)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(path, flags)        # O_NONBLOCK: opening a FIFO does not wait for a writer
    except FileNotFoundError:
        raise ModelError("no such file", path=where) from None
    except IsADirectoryError:
        raise ModelError("is a directory, not a models file", path=where) from None
    except OSError as e:
        raise ModelError(f"cannot read: {e.strerror or e}", path=where) from None
    chunks: list[bytes] = []
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise ModelError("is a directory, not a models file", path=where)
        if not stat.S_ISREG(st.st_mode):
            kind = next((k for test, k in _KINDS if test(st.st_mode)), "something else")
            raise ModelError(f"is not a regular file: it is {kind}; nothing was read",
                             path=where)
        if st.st_size > MAX_FILE_BYTES:
            raise ModelError(_too_large(st.st_size), path=where)
        size = 0
        while True:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            size += len(chunk)
            if size > MAX_FILE_BYTES:          # it grew while being read
                raise ModelError(_too_large(size), path=where)
            chunks.append(chunk)
    except OSError as e:
        raise ModelError(f"cannot read: {e.strerror or e}", path=where) from None
    finally:
        os.close(fd)
    return b"".join(chunks)


def decode_models(data: bytes, path: str | None = None) -> str:
    """The text of a models file's bytes: UTF-8 (a BOM skipped), newlines as Python's text
    mode reads them.  A file in UTF-16 or UTF-32 is refused naming its encoding; bytes that
    are not UTF-8 (Latin-1, say) with the line and column of the first.  Raises
    :class:`ModelError`."""
    return _decode(data, path).replace("\r\n", "\n").replace("\r", "\n")


def read_models_text(path: str | Path) -> str:
    """The text of a models file (:func:`read_models_bytes`, :func:`decode_models`)."""
    return decode_models(read_models_bytes(path), str(path))


def _too_large(size: int) -> str:
    return (f"is {size / 2 ** 20:.1f} MB, larger than the {MAX_FILE_BYTES // 2 ** 20} MB a "
            f"models file may have; nothing was read")


#: The byte order marks of UTF-32 (little-, big-endian) and UTF-16; UTF-32's are checked first
#: (UTF-32-LE's begins with UTF-16-LE's).
_UTF32_BOMS = (b"\xff\xfe\x00\x00", b"\x00\x00\xfe\xff")
_UTF16_BOMS = (b"\xff\xfe", b"\xfe\xff")


def _decode(data: bytes, where: str | None) -> str:
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    else:
        encoding = _wide_encoding(data)
        if encoding is not None:
            raise ModelError(f"{encoding} is not supported; save the file as UTF-8", path=where)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line, message = _not_utf8(data, e.start)
        raise ModelError(message, path=where, line=line) from None


def _wide_encoding(data: bytes) -> str | None:
    """"UTF-32" or "UTF-16" when ``data`` is text in one of them, with a byte order mark or
    without one (then the NUL bytes of ASCII characters give it away); else None."""
    if data[:4] in _UTF32_BOMS and _is_text(data, "utf-32"):
        return "UTF-32"
    if data[:2] in _UTF16_BOMS and _is_text(data, "utf-16"):
        return "UTF-16"
    if b"\x00" in data[:4096]:
        if len(data) % 4 == 0 and any(_is_text(data, e) for e in ("utf-32-le", "utf-32-be")):
            return "UTF-32"
        if len(data) % 2 == 0 and any(_is_text(data, e) for e in ("utf-16-le", "utf-16-be")):
            return "UTF-16"
    return None


def _not_utf8(data: bytes, start: int) -> tuple[int, str]:
    """The line of the first byte at ``start`` that is not UTF-8, and the message: the byte,
    its column (in characters) and a guess at the encoding."""
    line = data.count(b"\n", 0, start) + 1
    line_start = data.rfind(b"\n", 0, start) + 1
    column = len(data[line_start:start].decode("utf-8", errors="replace")) + 1
    # One byte alone between ASCII (é in "Café") is what Latin-1 or Windows-1252 text looks
    # like; a run of such bytes (\xff\xfe…) is some other encoding, or not text.
    alone = start + 1 == len(data) or data[start + 1] < 0x80
    try:
        data.decode("cp1252")
        guess = " (perhaps Latin-1 or Windows-1252)" if alone else ""
    except UnicodeDecodeError:
        guess = ""
    return line, (f"byte 0x{data[start]:02x} at column {column} is not UTF-8{guess}; save the "
                  f"file as UTF-8")


def _is_text(data: bytes, encoding: str) -> bool:
    """Whether ``data`` is text in ``encoding`` (UTF-16 or UTF-32): it decodes, and most of it
    is ASCII (a models file is keys, numbers and brackets)."""
    try:
        text = data.decode(encoding)
    except UnicodeDecodeError:
        return False
    return bool(text) and sum("\t" <= c < "\x80" for c in text) >= len(text) / 2


