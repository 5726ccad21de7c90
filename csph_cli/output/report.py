"""Shared pieces of validation reports: markdown tables, metrics, figures (matplotlib, Agg)."""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def metric(value: float, reference: float | None, unit: str = "", note: str = "") -> dict:
    """One measured number beside its reference, as validation.json stores it."""
    err = None
    if reference not in (None, 0) and value is not None and math.isfinite(value):
        err = 100.0 * (value - reference) / reference
    return {"value": value, "reference": reference, "error_percent": err, "unit": unit,
            "note": note}


def fmt(value, digits: int = 4) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    return str(value)


def markdown_table(header: list[str], rows: list[list]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(fmt(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def text_table(header: list[str], rows: list[list]) -> str:
    cells = [header] + [[fmt(v) for v in row] for row in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(header))]
    out = ["  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) for r in cells]
    out.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(out)


def save(fig, path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def figure(*args, **kwargs):
    return plt.subplots(*args, **kwargs)


def draw_flume(ax, walls, solid=None, still_level: float | None = None,
               x_range: tuple[float, float] | None = None, shift: float = 0.0) -> None:
    """The flume on a (x, z) figure: its walls and bed (polylines [[x, z], ...]), a solid's
    outline filled grey (the breakwater, as scene/geometry.breakwater_polygon gives it) and the
    still-water line over the water, from the left of `x_range` to the solid's face; every x
    minus `shift` (a figure drawn relative to the toe)."""
    for line in walls:
        xs, zs = zip(*line, strict=True)
        ax.plot([v - shift for v in xs], zs, color="k", lw=1.5, zorder=4)
    right = x_range[1] if x_range else None
    if solid is not None:
        poly = [[px - shift, pz] for px, pz in solid]
        ax.add_patch(plt.Polygon(poly, closed=True, facecolor="0.75", edgecolor="k", lw=1.5,
                                 zorder=4))
        if still_level is not None:  # where the still water meets the face
            (x0, z0), (x1, z1) = solid[0], solid[1]
            frac = min(1.0, max(0.0, (still_level - z0) / (z1 - z0))) if z1 != z0 else 0.0
            right = x0 + frac * (x1 - x0)
    if still_level is not None:
        left = x_range[0] if x_range else ax.get_xlim()[0] + shift
        right = right if right is not None else ax.get_xlim()[1] + shift
        ax.plot([left - shift, right - shift], [still_level, still_level], color="tab:blue",
                ls="--", lw=1.0, zorder=4, label="still water")
