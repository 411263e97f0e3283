"""The stage bar: ABMAT · EIGEN · RUN1 · … · RUN2, the stage being read marked."""

from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from ..stages import STAGE_NAMES


class StageBar(Widget):
    """THESIS1's stages in its order; the current one reversed, unreached ones dimmed and the
    one that stopped the run in red."""

    DEFAULT_CSS = """
    StageBar { height: 1; width: 1fr; }
    """

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.index = 0
        self.reached: frozenset[str] = frozenset()
        self.failed: str | None = None
        self.busy = False

    def show(self, index: int, reached: frozenset[str], failed: str | None,
             busy: bool) -> None:
        self.index, self.reached, self.failed, self.busy = index, reached, failed, busy
        self.refresh()

    @property
    def current(self) -> str:
        return STAGE_NAMES[self.index]

    def render(self) -> Text:
        width = self.size.width or 80
        sep = " · " if width >= 78 else "·"
        out = Text(no_wrap=True, overflow="ellipsis")
        for i, name in enumerate(STAGE_NAMES):
            if i:
                out.append(sep, style="dim")
            if i == self.index:
                style = "bold reverse"
                if name == self.failed:
                    style += " red"
                out.append(f"[{name}]" if width >= 76 else name, style=style)
            elif name == self.failed:
                out.append(name, style="bold red")
            elif name in self.reached:
                out.append(name)
            else:
                out.append(name, style="dim strike" if self.failed else "dim")
        if self.busy:
            out.append("  computing…", style="italic")
        return out
