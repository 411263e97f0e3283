"""ANSI text (what plotext builds) to plain text and to HTML: plain text by one regular
expression (the escape codes rich's ``Text.from_ansi`` reads, removed the way it removes them),
HTML through rich (``Text.from_ansi`` reads the codes, ``Console(record=True).export_html()``
writes the spans; rich is imported only then).  Also the colour of a plotext colour name, for
legends drawn beside a figure."""

from __future__ import annotations

import functools
import html
import io
import re

__all__ = ["uncolorize", "ansi_to_html", "html_page", "colored", "legend_style"]

#: The escape sequences rich's ANSI decoder (``rich.ansi.re_ansi``) takes out of a line: a
#: two-character escape, an OSC string, a one-character escape or a CSI sequence (SGR colours
#: among them).
_ESCAPES = re.compile(r"\x1b[0-?]|\x1b\].*?\x1b\\|\x1b(?:[@-Z\\-_]|\[[0-?]*[ -/]*[@-~])")
#: What rich's ``Text`` drops from plain text (``rich.control.STRIP_CONTROL_CODES``): bell,
#: backspace, vertical tab, form feed, carriage return.
_DROPPED = dict.fromkeys((7, 8, 11, 12, 13))


def uncolorize(text: str) -> str:
    """``text`` without its ANSI escape codes: the plain text of rich's
    ``Text.from_ansi(text)``, character for character (each line keeps what follows its last
    carriage return; bell, backspace, vertical tab and form feed go), by one regular
    expression — a plotext figure's colour codes took rich longer to read than plotext to draw
    the figure.  (``ESC (``, which rich reads as hiding the character after it, is left to
    rich itself; plotext never writes it.)"""
    if "\x1b" not in text:
        return text
    if "\x1b(" in text:
        from rich.text import Text

        return Text.from_ansi(text).plain
    if "\r" in text:
        text = "\n".join(line.rsplit("\r", 1)[-1] for line in text.split("\n"))
    return _ESCAPES.sub("", text).translate(_DROPPED)


def ansi_to_html(text: str) -> str:
    """Text with ANSI colour codes as HTML spans (inline styles; the characters escaped),
    without a page around it."""
    from rich.console import Console
    from rich.text import Text

    console = Console(record=True, file=io.StringIO(), width=10_000, color_system="truecolor",
                      force_terminal=True, legacy_windows=False)
    console.print(Text.from_ansi(text), end="", soft_wrap=True, crop=False)
    return console.export_html(inline_styles=True, code_format="{code}")


def html_page(title: str, ansi_text: str, caption: str | None = None) -> str:
    """A standalone HTML page holding ``ansi_text`` in a <pre> (its colours kept)."""
    cap = f"<p class=\"caption\">{html.escape(caption)}</p>\n" if caption else ""
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
            f"<title>{html.escape(title)}</title>\n"
            "<style>body{background:#fff;color:#000;font-family:sans-serif}"
            "pre{font-family:'DejaVu Sans Mono',Menlo,Consolas,monospace;font-size:12px;"
            "line-height:1.15}.caption{font-style:italic}</style></head><body>\n"
            f"<pre>{ansi_to_html(ansi_text)}</pre>\n{cap}</body></html>\n")


def colored(text: str, color: str) -> str:
    """``text`` in plotext's colour ``color`` (ANSI codes, as plotext draws its traces)."""
    import plotext

    return plotext.colorize(text, color)


@functools.lru_cache(maxsize=None)
def legend_style(color: str) -> "Style":
    """The rich style of plotext's colour ``color`` (a legend beside a plotext figure shows
    its traces' own colours)."""
    from rich.style import Style
    from rich.text import Text

    spans = Text.from_ansi(colored("x", color)).spans
    return spans[0].style if spans else Style()
