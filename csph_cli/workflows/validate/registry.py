"""The validations `csph validate NAME` knows: what each accepts, how it runs, how it measures
finished runs (`--from`), where it writes its report. The command line is declarations over
this table; a validation's own module does the work."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

DEFAULT_SCHEME = "modern"


@dataclass
class Request:
    """What the command line asked of a validation, checked against its declaration."""
    out: Path
    schemes: tuple[str, ...] = (DEFAULT_SCHEME,)
    sph: dict = field(default_factory=dict)  # --set sph.KEY overrides, beside the scheme
    spacing: float | None = None
    spacings: list[float] | None = None
    end: float | None = None
    runs: list[Path] | None = None
    rows: list[str] | None = None
    progress: bool = False
    echo: Callable = print

    def sph_of(self, scheme: str) -> dict:
        return {"scheme": scheme, **self.sph}


@dataclass(frozen=True)
class Validation:
    name: str
    what: str  # one line for --help
    options: frozenset[str]  # of: spacing, spacings, end, scheme, set, from, rows
    run: Callable[[Request], Path]  # runs (or measures --from) and returns the report
    schemes: tuple[str, ...] = ("paper", "modern")  # the schemes --scheme may name
    several_schemes: bool = False  # --scheme paper,modern runs each, side by side
    default_schemes: tuple[str, ...] = (DEFAULT_SCHEME,)
    min_spacings: int = 2  # --spacings: at least this many
    from_runs: str = ""  # what --from takes, for its error line
    check_runs: Callable[[list[Path]], str | None] | None = None  # a message if they do not fit


def _zhang(r: Request) -> Path:
    from . import zhang2001 as zh

    if r.spacings:
        from .convergence import sweep

        sweep(r.spacings, r.out, end=r.end, echo=r.echo, sph=r.sph_of(r.schemes[0]))
        return r.out / "convergence.md"
    if r.runs:
        zh.measure_run(r.runs[0], r.out, echo=r.echo)
        return r.out / "report.md"
    reports = []
    for scheme in r.schemes:
        out = r.out / scheme if len(r.schemes) > 1 else r.out
        zh.run_one(r.spacing, out, end=r.end, progress=r.progress, echo=r.echo,
                   sph=r.sph_of(scheme))
        reports.append(out / "report.md")
    return reports[-1] if len(reports) == 1 else r.out


def _zhang_runs(runs: list[Path]) -> str | None:
    if len(runs) != 1:
        return "zhang2001 takes one run folder"
    if not all((runs[0] / n).exists() for n in ("case.yaml", "gauges.nc", "summary.json")):
        return f"{runs[0]}: not a run folder"
    return None


def _still_tank(r: Request) -> Path:
    from .still_tank import run_still_tank

    run_still_tank(r.out, spacing=r.spacing, end=r.end, echo=r.echo, sph=r.sph_of(r.schemes[0]))
    return r.out / "report.md"


def _propagation(r: Request) -> Path:
    from .propagation import run_propagation

    run_propagation(r.out, spacing=r.spacing, end=r.end, sph=r.sph_of(r.schemes[0]),
                    progress=r.progress, echo=r.echo)
    return r.out / "report.md"


def _dambreak(r: Request) -> Path:
    from .dambreak import run_dambreak

    run_dambreak(r.out, spacing=r.spacing, end=r.end, sph=r.sph_of(r.schemes[0]),
                 progress=r.progress, echo=r.echo)
    return r.out / "report.md"


def _ablation(r: Request) -> Path:
    from .ablation import run_ablation

    run_ablation(r.out, spacing=r.spacing, rows=r.rows, echo=r.echo)
    return r.out / "ablation.md"


def _streaming(r: Request) -> Path:
    from .streaming import run_streaming

    run_streaming(r.out, schemes=r.schemes, spacing=r.spacing, runs=r.runs, progress=r.progress,
                  echo=r.echo, sph=r.sph_of(r.schemes[0]))
    return r.out / "report.md"


def _streaming_runs(runs: list[Path]) -> str | None:
    for run in runs:
        if not (run / "streaming.nc").exists():
            return (f"{run}: no streaming.nc there (a finished run with "
                    "analysis.steady_streaming)")
    return None


def _absorption(r: Request) -> Path:
    from .absorption import run_absorption

    runs = dict(zip(("zone", "wall", "rigid"), r.runs, strict=True)) if r.runs else None
    run_absorption(r.out, spacing=r.spacing, runs=runs, progress=r.progress, echo=r.echo,
                   sph=r.sph)
    return r.out / "report.md"


def _absorption_runs(runs: list[Path]) -> str | None:
    return None if len(runs) == 3 else "absorption takes three run folders"


def _loads(r: Request) -> Path:
    from .loads import run_loads

    spacings = r.spacings or ([r.spacing] if r.spacing else None)
    run_loads(r.out, **({"spacings": spacings} if spacings else {}),
              sph=r.sph_of(r.schemes[0]), echo=r.echo)
    return r.out / "report.md"


def _stokes(r: Request) -> Path:
    from .stokes import run_stokes

    run_stokes(r.out, spacing=r.spacing, sph=r.sph, echo=r.echo)
    return r.out / "report.md"


def _progressive(r: Request) -> Path:
    from .progressive import run_progressive

    run_progressive(r.out, spacing=r.spacing, sph=r.sph, echo=r.echo)
    return r.out / "report.md"


def _still_water(r: Request) -> Path:
    from .still_water import run_still_water

    run_still_water(r.out, spacing=r.spacing, sph=r.sph, end=r.end, runs=r.runs, echo=r.echo)
    return r.out / "report.md"


def _still_water_runs(runs: list[Path]) -> str | None:
    from .still_water import AT_REST_BELOW

    at_rest = 0
    for run in runs:
        if not all((run / n).exists() for n in ("case.yaml", "streaming.nc", "streaming.json")):
            return (f"{run}: not a finished run with analysis.steady_streaming (case.yaml, "
                    "streaming.nc, streaming.json)")
        from ...case import load_case

        case = load_case(run / "case.yaml")
        if case.geometry.breakwater is None or case.geometry.wavemaker is None:
            return f"{run}: not a run of the study's flume (a wavemaker and a breakwater)"
        at_rest += case.geometry.wavemaker.height < AT_REST_BELOW
    return None if at_rest else ("still_water needs a run at rest among them (geometry."
                                 f"wavemaker.height below {AT_REST_BELOW:g} m)")


def _surface_gauge(r: Request) -> Path:
    from .surface_gauge import run_surface_gauge

    run_surface_gauge(r.out, spacing=r.spacing, sph=r.sph_of(r.schemes[0]), echo=r.echo)
    return r.out / "report.md"


_RUN = frozenset({"spacing", "end", "scheme", "set"})
VALIDATIONS: dict[str, Validation] = {v.name: v for v in (
    Validation("zhang2001", "the paper's standing wave at a wall against Zhang et al. 2001 and "
               "theory; --spacings: error against run time", _RUN | {"spacings", "from"},
               _zhang, several_schemes=True, from_runs="one run folder (its run/: case.yaml, "
               "gauges.nc, summary.json), finished or stopped after its window",
               check_runs=_zhang_runs),
    Validation("still_tank", "a tank at rest stays at rest", _RUN, _still_tank),
    Validation("propagation", "a flap's wave down a flume against linear theory", _RUN,
               _propagation),
    Validation("dambreak", "collapsing columns against Martin & Moyce, Buchner and Lobovsky",
               _RUN, _dambreak),
    Validation("ablation", "the paper's scheme one ingredient at a time (its rows set their "
               "schemes)", frozenset({"spacing", "rows"}), _ablation, schemes=()),
    Validation("streaming", "the bed streaming at a vertical wall against Longuet-Higgins",
               frozenset({"spacing", "scheme", "set", "from"}), _streaming,
               several_schemes=True, default_schemes=("paper", "modern"),
               from_runs="run folders of the vertical-wall case", check_runs=_streaming_runs),
    Validation("absorption", "the absorbing paddle and the damping zone (the modern scheme)",
               frozenset({"spacing", "scheme", "set", "from"}), _absorption,
               schemes=("modern",), from_runs="three run folders, in this order: zone, wall, "
               "rigid", check_runs=_absorption_runs),
    Validation("loads", "still water beside walls, wall forces and pressures, the paddle's "
               "load", frozenset({"spacing", "spacings", "scheme", "set"}), _loads,
               min_spacings=1),
    Validation("stokes", "Stokes' second problem: the oscillating layer over a bed, each wall "
               "treatment, against the exact solution", frozenset({"spacing", "set"}), _stokes,
               schemes=("modern",)),
    Validation("progressive_streaming", "the mean flow under a progressive wave in a "
               "periodic flume, Eulerian and Lagrangian, against Longuet-Higgins",
               frozenset({"spacing", "set"}), _progressive, schemes=("modern",)),
    Validation("still_water", "the breakwater study's flumes at rest: the mean flow that "
               "bounds what the study may call streaming",
               frozenset({"spacing", "end", "set", "from"}), _still_water, schemes=("modern",),
               from_runs="run folders of the study's flumes, at rest and (to compare) with "
               "waves", check_runs=_still_water_runs),
    Validation("surface_gauge", "a standing wave's height from its energy against the surface "
               "gauges' two methods, in a periodic flume", frozenset({"spacing", "set"}),
               _surface_gauge, schemes=("modern",)),
)}
