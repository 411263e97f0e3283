"""Text from a file, made safe to show: the bottom of thesis1's import graph (the standard
library only).

A models file is somebody else's text.  A name such as ``"evil\\x1b]0;pwned\\x07"`` would set the
terminal's title if it were printed as it stands, an OSC 52 sequence would write the clipboard,
and a newline in a key would forge a second line of an error message.  Every name, description,
key and value that came from a file passes through :func:`printable` before it reaches a
terminal, in the app and in every batch line (stdout and stderr).
"""

from __future__ import annotations

import unicodedata

__all__ = ["printable"]

#: The Unicode categories shown as escapes, never sent: control characters (Cc: C0, DEL and
#: the C1 controls, 0x9b being a one-byte CSI), format characters (Cf: the bidirectional
#: overrides and isolates, the zero-width marks, the soft hyphen, U+061C …), the line and
#: paragraph separators (Zl, Zp) and lone surrogates (Cs).
_ESCAPED_CATEGORIES = frozenset({"Cc", "Cf", "Zl", "Zp", "Cs"})
_NAMED = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def _escape(ch: str) -> str:
    if ch in _NAMED:
        return _NAMED[ch]
    code = ord(ch)
    if code <= 0xFF:
        return f"\\x{code:02x}"
    return f"\\u{code:04x}" if code <= 0xFFFF else f"\\U{code:08x}"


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
    if s.isprintable():
        return s
    return "".join(_escape(c) if unicodedata.category(c) in _ESCAPED_CATEGORIES
                   and not (keep_newlines and c == "\n") else c for c in s)
