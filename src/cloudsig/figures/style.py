"""One figure style for every figure (config ``figures.style``: dpi, font_size, cmap).

matplotlib is imported inside the functions, with the Agg backend, so importing this module is
cheap and never opens a display.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

__all__ = ["DEFAULT_STYLE", "colors", "plot_placeholder", "pyplot", "resolve_style", "save_figure"]

#: The style used when a key is missing from config ``figures.style``.
DEFAULT_STYLE: dict[str, Any] = {"dpi": 150, "font_size": 9, "cmap": "viridis"}


def resolve_style(style: Mapping[str, Any] | None) -> dict[str, Any]:
    """``DEFAULT_STYLE`` updated with the given keys."""
    out = dict(DEFAULT_STYLE)
    out.update({k: v for k, v in (style or {}).items() if v is not None})
    return out


def pyplot(style: Mapping[str, Any] | None = None) -> Any:
    """``matplotlib.pyplot`` on the Agg backend with the style's font size applied."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = resolve_style(style)
    size = float(s["font_size"])
    plt.rcParams.update(
        {
            "font.size": size,
            "axes.titlesize": size + 1,
            "axes.labelsize": size,
            "xtick.labelsize": size - 1,
            "ytick.labelsize": size - 1,
            "legend.fontsize": size - 1,
            "figure.titlesize": size + 2,
            "image.cmap": str(s["cmap"]),
            "axes.grid": False,
            "pdf.fonttype": 3,
        }
    )
    return plt


def colors(style: Mapping[str, Any] | None, n: int) -> list[Any]:
    """``n`` colours sampled from the style's colormap (ends trimmed, so none is white)."""
    import matplotlib

    cmap = matplotlib.colormaps[str(resolve_style(style)["cmap"])]
    if n <= 1:
        return [cmap(0.35)]
    return [cmap(0.15 + 0.7 * i / (n - 1)) for i in range(n)]


def save_figure(fig: Any, outputs: Sequence[str | os.PathLike[str]], style: Mapping[str, Any] | None = None) -> None:
    """Save ``fig`` to every path (format from the extension: PNG at the style's dpi, PDF) and close it."""
    import matplotlib.pyplot as plt

    dpi = int(resolve_style(style)["dpi"])
    try:
        for path in outputs:
            target = Path(path)
            target.parent.mkdir(parents=True, exist_ok=True)
            fig.savefig(target, dpi=dpi, metadata=_metadata(target))
    finally:
        plt.close(fig)


def _metadata(target: Path) -> dict[str, Any]:
    # Fixed metadata: no creation date, so re-drawing the same figure gives the same PDF bytes.
    if target.suffix.lower() == ".pdf":
        return {"CreationDate": None, "Creator": "cloudsig"}
    if target.suffix.lower() == ".png":
        return {"Software": "cloudsig"}
    return {}


def plot_placeholder(message: str, outputs: Sequence[str | os.PathLike[str]],
                     style: Mapping[str, Any] | None = None, title: str = "") -> None:
    """A figure that only says why there is nothing to draw (e.g. an example class absent
    from a folder dataset), so that every planned figure exists."""
    plt = pyplot(style)
    fig, ax = plt.subplots(figsize=(5.0, 2.2), constrained_layout=True)
    ax.axis("off")
    ax.text(0.5, 0.5, message, ha="center", va="center", wrap=True, transform=ax.transAxes)
    if title:
        ax.set_title(title)
    save_figure(fig, outputs, style)
