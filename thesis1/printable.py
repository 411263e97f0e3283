"""Text from a file, made safe to show: the bottom of thesis1's import graph (nothing imported).

A models file is somebody else's text.  A name such as ``"evil\\x1b]0;pwned\\x07"`` would set the
terminal's title if it were printed as it stands, an OSC 52 sequence would write the clipboard,
and a newline in a key would forge a second line of an error message.  Every name, description,
key and value that came from a file passes through :func:`printable` before it reaches a
terminal, in the app and in every batch line (stdout and stderr).
"""

from __future__ import annotations

__all__ = ["printable"]

# C0 controls, DEL and the C1 controls (0x80-0x9f: 0x9b is a one-byte CSI), and the Unicode
# format characters that reorder or hide text (bidirectional overrides and isolates, the
# zero-width marks): shown as escapes, never sent.
_NAMED = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}
_INVISIBLE = frozenset([0x200B, 0x200C, 0x200D, 0x200E, 0x200F, 0x2028, 0x2029, 0xFEFF,
                        *range(0x202A, 0x202F), *range(0x2066, 0x206A)])


def _escape(ch: str) -> str:
    if ch in _NAMED:
        return _NAMED[ch]
    code = ord(ch)
    return f"\\x{code:02x}" if code <= 0xFF else f"\\u{code:04x}"


def _unsafe(code: int) -> bool:
    return code < 0x20 or 0x7F <= code <= 0x9F or code in _INVISIBLE


def printable(text: object, *, keep_newlines: bool = False) -> str:
    """``text`` with every control character escaped (``\\x1b``, ``\\n``, ``\\x9b``,
    ``\\u202e``), so that one line stays one line and nothing in it drives the terminal.

    ``keep_newlines`` keeps ``\\n`` (a description shown over several lines); everything else
    is still escaped.  A backslash is left as it is: the escapes are for a reader, not a parser.

    >>> printable("evil\\x1b]0;pwned\\x07")
    'evil\\\\x1b]0;pwned\\\\x07'
    >>> printable("two\\nlines")
    'two\\\\nlines'
    """
    s = str(text)
    if not any(_unsafe(ord(c)) for c in s):
        return s
    return "".join(c if not _unsafe(ord(c)) or (keep_newlines and c == "\n") else _escape(c)
                   for c in s)
