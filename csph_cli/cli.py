"""The command line: csph run | check | validate | compare | sweep | stability | bench."""

import os
import sys
import time
from pathlib import Path

import typer
from rich.console import Console

from .case import CaseError, load_case, resolved_yaml
from .run.assemble import paddle_of
from .scene import SceneError, build_scene
from .workflows.validate.registry import VALIDATIONS, Request

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="csph: 2D weakly compressible SPH for wave flumes.")
err = Console(stderr=True)
ThreadsOption = typer.Option(None, "--threads",
                             help="CPU threads (default: the cores idle at the start)")


def _threads(n: int | None, pick: bool = True) -> str:
    """Set numba's thread count: n, or (pick) the cores idle now, since a parallel loop beside
    other work waits at every barrier for its descheduled threads (docs/developer/performance.md).
    Returns what was chosen and why, e.g. '2 threads (2 of 2 cores idle)'."""
    import numba

    cores = numba.config.NUMBA_NUM_THREADS
    if n is not None:
        if not 1 <= n <= cores:
            _fail(f"--threads: {n} is not available; allowed: 1 to {cores}")
        numba.set_num_threads(n)
        return _plural(n, "thread") + " (--threads)"
    if not pick:
        return _plural(numba.get_num_threads(), "thread")
    idle = _idle_cores(cores)
    numba.set_num_threads(max(1, idle))
    return f"{_plural(max(1, idle), 'thread')} ({idle} of {_plural(cores, 'core')} idle)"


def _plural(n: int, word: str) -> str:
    return f"{n} {word}{'' if n == 1 else 's'}"


def _idle_cores(cores: int, sample_s: float = 0.2) -> int:
    """Cores not busy with other work, from /proc/stat over sample_s (the 1-minute load average
    where there is none), 0 to `cores`."""
    busy = _busy_cpus(sample_s)
    if busy is None:
        busy = os.getloadavg()[0] if hasattr(os, "getloadavg") else 0.0
    return max(0, min(cores, round((os.cpu_count() or cores) - busy)))


def _busy_cpus(sample_s: float) -> float | None:
    """CPUs' worth of busy time over sample_s: user, system, irq and steal, not idle or iowait."""
    def read():
        with open("/proc/stat") as f:
            ticks = [int(v) for v in f.readline().split()[1:9]]
        return sum(ticks), ticks[3] + ticks[4]

    try:
        total0, idle0 = read()
        time.sleep(sample_s)
        total1, idle1 = read()
    except (OSError, ValueError):
        return None
    if total1 <= total0:
        return None
    return (1.0 - (idle1 - idle0) / (total1 - total0)) * (os.cpu_count() or 1)


def _fail(message: str, code: int = 2):
    from rich.markup import escape

    # escaped: messages quote values such as [0.8, 1.2] or [[0, 0.6], [0, 0]], not markup
    err.print(f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True)
    raise typer.Exit(code)


SetOption = typer.Option(None, "--set", help="override a case key: KEY=VALUE, dotted keys, "
                         "the value read as YAML (e.g. --set sph.scheme=modern); repeatable")


def parse_sets(sets: list[str] | None) -> dict:
    """--set KEY=VALUE pairs as case overrides; the value is read as YAML (numbers stay numbers,
    `{type: fourtakas}` is a mapping)."""
    import yaml

    from .case import CaseLoader

    out = {}
    for item in sets or []:
        key, sep, text = item.partition("=")
        if not sep or not key.strip() or any(not part for part in key.strip().split(".")):
            _fail(f"--set: {item!r}; allowed: KEY=VALUE with a dotted case key, e.g. "
                  "sph.scheme=modern")
        try:
            out[key.strip()] = yaml.load(text, Loader=CaseLoader) if text.strip() else None
        except yaml.YAMLError:
            _fail(f"--set: {item!r}: the value is not valid YAML")
    return out


def _load(case_file: Path, spacing: float | None, end: float | None, out: Path | None,
          sets: list[str] | None = None):
    overrides = parse_sets(sets)
    if spacing is not None:
        overrides["fluid.spacing"] = spacing
    if end is not None:
        overrides["time.end"] = end
    if out is not None:
        overrides["output.dir"] = str(out)
    try:
        case = load_case(case_file, overrides)
        scene = build_scene(case)
        paddle_of(case, scene)  # a stroke the flap cannot make is a case error too
    except (CaseError, SceneError) as exc:
        _fail(str(exc) if isinstance(exc, CaseError) else f"{case_file}: {exc}")
    return case, scene


@app.command()
def run(case_file: Path = typer.Argument(..., help="YAML case file"),
        out: Path = typer.Option(None, "--out", help="output folder (default runs/<name>)"),
        spacing: float = typer.Option(None, "--spacing", help="override fluid.spacing"),
        end: float = typer.Option(None, "--end", help="override time.end"),
        threads: int = ThreadsOption,
        quiet: bool = typer.Option(False, "--quiet", help="no progress line"),
        resume: Path = typer.Option(None, "--resume",
                                    help="continue the run in this folder from its checkpoint"),
        sets: list[str] = SetOption):
    """Run a case: VTU frames, NetCDF gauges, summary.json, case.yaml."""
    chosen = _threads(threads)
    if resume is not None:
        if out is not None and Path(out) != resume:
            _fail("--resume: give the run folder once (--resume DIR), without --out")
        out = resume
        if not (resume / "checkpoint.npz").exists():
            _fail(f"--resume: {resume / 'checkpoint.npz'} not found; allowed: the folder of a "
                  "run with output.checkpoint_every > 0")
    case, scene = _load(case_file, spacing, end, out, sets)
    from .run.checkpoint import CheckpointMismatch
    from .run.runner import EXIT_UNSTABLE, RunInterrupted, SettleError, run_case

    try:
        result = run_case(case, progress=not quiet and sys.stderr.isatty(), console=err,
                          resume=resume is not None, scene=scene)
    except RunInterrupted as stopped:  # its outputs are written: report them, exit 130
        result = stopped.result
    except CheckpointMismatch as exc:
        _fail(f"--resume: {exc}")
    except SettleError as exc:
        err.print(f"{case_file}: {exc}", highlight=False, soft_wrap=True)
        raise typer.Exit(EXIT_UNSTABLE) from None
    s = result.summary
    line = (f"{case.name}: {s['status']} at t = {s['t_end']:.4g} s, {s['steps']} steps, "
            f"{s['n_fluid']} fluid + {s['n_boundary']} boundary particles, "
            f"{s['wall_time_s']:.1f} s wall, {s['particle_steps_per_s']:.3g} particle-steps/s "
            f"on {chosen} -> {result.out_dir}")
    if s["status"] == "ok":
        typer.echo(line)
    else:
        err.print(line, highlight=False, soft_wrap=True)
        if s.get("diagnosis"):
            err.print(f"diagnosis: {s['diagnosis']}", highlight=False, soft_wrap=True)
    if s["status"] == "fluid_lost":
        err.print(f"[yellow]warning:[/] {_lost_text(s)}", highlight=False, soft_wrap=True)
    report = result.out_dir / "streaming.json"
    if "streaming" in s and report.exists():  # the steady streaming's findings, as it wrote them
        import json

        typer.echo(f"steady streaming ({report}):")
        for line in json.loads(report.read_text()).get("findings", []):
            typer.echo(f"  {line}")
    raise typer.Exit(result.exit_code)


def _lost_text(s: dict) -> str:
    return (f"{100 * s['fluid_lost_fraction']:.1f} % of the fluid was lost ({s['n_leaked']} "
            f"through a wall or behind the paddle, {s['n_escaped']} out of the domain through a "
            f"wall, {s['n_casualties']} retired for their density); the results are suspect")


@app.command()
def check(case_file: Path = typer.Argument(..., help="YAML case file"),
          spacing: float = typer.Option(None, "--spacing", help="override fluid.spacing"),
          end: float = typer.Option(None, "--end", help="override time.end"),
          sets: list[str] = SetOption):
    """Validate a case and estimate its cost, without running it."""
    from .run.checks import estimate, warnings

    case, scene = _load(case_file, spacing, end, None, sets)
    typer.echo(resolved_yaml(case))
    e = estimate(case, scene)
    typer.echo(f"# particles: {e['n_fluid']} fluid + {e['n_boundary']} boundary = "
               f"{e['n_total']}")
    typer.echo(f"# h {e['h']:.4g} m, c_s {e['sound_speed']:.4g} m/s, LJ D {e['lj_D']:.4g} m2/s2"
               + (f", paddle stroke {e['paddle_stroke']:.4g} m" if e["paddle_stroke"] else ""))
    typer.echo(f"# time step about {e['dt_estimate_s']:.3g} s, about {e['steps_estimate']:,} "
               f"steps, {e['particle_steps_estimate']:.3g} particle-steps, memory about "
               f"{e['memory_bytes'] / 2**20:.1f} MiB")
    for w in warnings(case, scene):
        err.print(f"[yellow]warning:[/] {w}", highlight=False, soft_wrap=True)


OPTION_FLAGS = {"spacing": "--spacing", "spacings": "--spacings", "end": "--end",
                "scheme": "--scheme", "set": "--set", "from": "--from", "rows": "--rows"}


def _validation_sph(schemes: tuple[str, ...], sets: list[str] | None) -> dict:
    """The --set sph.KEY overrides every run of a validation gets beside its scheme (a
    candidate ingredient through a validation; the scene itself stays the validation's),
    checked against each of its schemes."""
    from .case.loader import apply_overrides, check_sph

    overrides = parse_sets(sets)
    for key in overrides:
        if not key.startswith("sph.") or key == "sph.scheme":
            _fail(f"--set {key}: a validation fixes its scene; allowed: sph.* keys other than "
                  "sph.scheme (use --scheme), e.g. --set sph.viscosity=laminar")
    data = {"sph": {}}
    try:
        apply_overrides(data, overrides, "--set")
        for scheme in schemes:
            check_sph({**data["sph"], "scheme": scheme}, "--set")
    except CaseError as exc:
        _fail(str(exc))
    return data["sph"]


def _validation_schemes(v, scheme: str | None) -> tuple[str, ...]:
    if scheme is None:
        return v.default_schemes
    names = tuple(s.strip() for s in scheme.split(",") if s.strip())
    several = "paper,modern (side by side)" if v.several_schemes else "one of them"
    if (not names or any(s not in v.schemes for s in names) or len(set(names)) < len(names)
            or (len(names) > 1 and not v.several_schemes)):
        _fail(f"--scheme: {scheme!r} for {v.name}; allowed: {', '.join(v.schemes)}"
              + (f", or {several}" if len(v.schemes) > 1 else ""))
    return names


def _ablation_rows(rows: str) -> list[str]:
    """--rows as a list of known ablation rows (one line and exit 2 otherwise)."""
    from .workflows.validate.ablation import ROWS

    names = [r.strip() for r in rows.split(",") if r.strip()]
    unknown = [r for r in names if r not in ROWS]
    if unknown or not names:
        what = f"unknown row(s) {', '.join(unknown)}" if unknown else "no row named"
        _fail(f"--rows: {rows!r}: {what}; allowed: {', '.join(ROWS)}")
    return names


@app.command()
def validate(name: str = typer.Argument(..., help=" | ".join(VALIDATIONS)),
             spacing: float = typer.Option(None, "--spacing", help="particle spacing dx"),
             spacings: str = typer.Option(None, "--spacings",
                                          help="zhang2001, loads: a sweep, e.g. "
                                          "0.04,0.03,0.02"),
             end: float = typer.Option(None, "--end", help="override the simulated time"),
             out: Path = typer.Option(None, "--out", help="default runs/validate/<name>"),
             scheme: str = typer.Option(None, "--scheme",
                                        help="sph.scheme of every run: modern (the default) | "
                                        "paper; zhang2001 and streaming: paper,modern side by "
                                        "side (streaming's default)"),
             runs: list[Path] = typer.Option(None, "--from",
                                             help="streaming, absorption, zhang2001: measure "
                                             "these run folders instead of running "
                                             "(absorption: zone, wall, rigid; zhang2001: "
                                             "one, finished or stopped after its window)"),
             threads: int = ThreadsOption,
             sets: list[str] = typer.Option(None, "--set",
                                            help="an sph key for every run, KEY=VALUE read "
                                            "as YAML (e.g. --set sph.viscosity=laminar); "
                                            "repeatable"),
             rows: str = typer.Option(None, "--rows",
                                      help="ablation: only these rows, e.g. dynamic,symplectic "
                                      "(default all)")):
    """Run a validation against published references; writes report.md and validation.json."""

    v = VALIDATIONS.get(name)
    if v is None:
        _fail(f"validate: unknown validation {name!r}; allowed: {', '.join(VALIDATIONS)}")
    given = {"spacing": spacing, "spacings": spacings, "end": end, "scheme": scheme,
             "set": sets or None, "from": runs or None, "rows": rows}
    for option, value in given.items():
        if value is not None and option not in v.options:
            takes = sorted(OPTION_FLAGS[o] for o in v.options)
            _fail(f"{OPTION_FLAGS[option]}: not an option of the {name} validation; allowed: "
                  + (", ".join(takes) if takes else "none") + ", --out, --threads")
    schemes = _validation_schemes(v, scheme)
    req = Request(out=out or Path("runs") / "validate" / name,
                  schemes=schemes, sph=_validation_sph(schemes or ("modern",), sets),
                  spacing=spacing, end=end, progress=sys.stderr.isatty(), echo=typer.echo)
    if spacings is not None:
        try:
            req.spacings = [float(x) for x in spacings.split(",") if x.strip()]
        except ValueError:
            _fail(f"--spacings: {spacings!r} is not a list of numbers; allowed: e.g. 0.04,0.02")
        if len(req.spacings) < v.min_spacings or min(req.spacings, default=0) <= 0:
            _fail(f"--spacings: {spacings!r}; allowed: {v.min_spacings} or more positive "
                  "spacings")
        if runs:
            _fail("--spacings: not with --from (a sweep runs its own runs)")
    if runs:
        wrong = v.check_runs(list(runs)) if v.check_runs else None
        if wrong:
            _fail(f"--from: {wrong}; allowed: {v.from_runs}")
        req.runs = list(runs)
    if rows is not None:
        req.rows = _ablation_rows(rows)
    if spacing is not None and spacing <= 0:
        _fail(f"--spacing: {spacing:g}; allowed: > 0")
    if end is not None and end <= 0:
        _fail(f"--end: {end:g}; allowed: > 0")
    _threads(threads)
    try:
        report = v.run(req)
    except CaseError as exc:  # e.g. a --scheme the case schema does not know (yet)
        _fail(str(exc))
    except ValueError as exc:  # a --from run that cannot be measured
        if not runs:
            raise
        _fail(f"--from {exc}")
    except KeyboardInterrupt:  # a signal in a run (or between them): nothing measured
        err.print(f"interrupted: no report; the runs so far are under {req.out}",
                  highlight=False)
        raise typer.Exit(130) from None
    typer.echo(f"report: {report}")


@app.command()
def compare(run_dirs: list[Path] = typer.Argument(..., help="finished run folders"),
            out: Path = typer.Option(Path("runs/slopes"), "--out", help="report folder")):
    """The breakwater-slope study from finished runs: table, Figure 9, streaming panels."""
    from .workflows.compare import CompareError
    from .workflows.compare import compare as run_compare

    try:
        run_compare(run_dirs, out, echo=typer.echo)
    except CompareError as exc:
        _fail(str(exc))
    typer.echo(f"report: {out / 'report.md'}")


@app.command()
def sweep(sweep_file: Path = typer.Argument(..., help="YAML sweep file (docs/user/sweeps.md)"),
          out: Path = typer.Option(None, "--out", help="sweep folder (default runs/<name>)"),
          scheduler: str = typer.Option(None, "--scheduler",
                                        help="address of a running Dask scheduler, e.g. "
                                        "tcp://host:8786 (default: a local cluster)"),
          workers: int = typer.Option(None, "--workers",
                                      help="local worker processes (default: min(runs, cores))"),
          sets: list[str] = SetOption):
    """Run the product of a sweep file's parameters on Dask: one folder a run, sweep.csv."""
    from .workflows.sweep import SweepError, run_sweep
    from .workflows.sweep_plan import plan_sweep

    if workers is not None and (workers < 1 or scheduler):
        _fail(f"--workers: {workers}; allowed: 1 or more, without --scheduler (a running "
              "cluster has its own workers)")
    overrides = parse_sets(sets)
    try:
        plan = plan_sweep(sweep_file, overrides, out)
        result = run_sweep(plan, scheduler=scheduler, workers=workers, console=err)
    except SweepError as exc:
        _fail(str(exc))
    failed = result.failed
    typer.echo(f"{plan.name}: {len(result.records) - len(failed)} of {len(result.records)} runs "
               f"finished, {len(failed)} failed, {result.wall_time_s:.1f} s wall -> "
               f"{plan.out / 'sweep.csv'}")
    raise typer.Exit(result.exit_code)


@app.command()
def stability(out: Path = typer.Option(Path("runs/stability"), "--out", help="report folder"),
              quick: bool = typer.Option(False, "--quick", help="the reduced matrix, for CI"),
              threads: int = ThreadsOption,
              scheme: str = typer.Option("modern", "--scheme", help="modern (the default) | paper"),
              only: str = typer.Option(None, "--only",
                                       help="these scenes only, comma separated, in order"),
              sets: list[str] = SetOption):
    """Run the matrix of stiff and extreme scenes; writes stability.md and stability.json."""
    _threads(threads)
    from .workflows.stability import stability as run_matrix

    if scheme not in ("paper", "modern"):
        _fail(f"--scheme: {scheme!r}; allowed: paper, modern")
    names = [v.strip() for v in only.split(",") if v.strip()] if only else None
    try:
        run_matrix(out, quick=quick, echo=typer.echo, scheme=scheme, only=names,
                   sets=parse_sets(sets))
    except (ValueError, CaseError) as exc:
        _fail(str(exc))
    typer.echo(f"report: {out / 'stability.md'}")


@app.command()
def bench(threads: int = ThreadsOption,
          sizes: str = typer.Option("10000,40000,160000", "--sizes",
                                    help="particle counts, comma separated"),
          steps: int = typer.Option(None, "--steps", help="timed steps per size"),
          json_file: Path = typer.Option(None, "--json", help="write the results here"),
          first_step: bool = typer.Option(False, "--first-step",
                                          help="also time the first step, cold and cached"),
          scheme: str = typer.Option("modern", "--scheme",
                                     help="modern (the default) | paper, or both: "
                                     "paper,modern")):
    """Particle-steps per second on a fixed dam-break scene (1 thread and all cores)."""
    from .workflows.bench import run_bench

    try:
        counts = [int(float(s)) for s in sizes.split(",") if s.strip()]
    except ValueError:
        _fail(f"--sizes: {sizes!r} is not a list of particle counts; allowed: e.g. 10000,40000")
    if not counts or min(counts) < 100:
        _fail(f"--sizes: {sizes!r}; allowed: particle counts of 100 or more")
    schemes = [v.strip() for v in scheme.split(",") if v.strip()]
    if not schemes or any(v not in ("paper", "modern") for v in schemes):
        _fail(f"--scheme: {scheme!r}; allowed: paper, modern or paper,modern")
    _threads(threads, pick=False)  # the bench sets its own counts: 1 and all cores
    run_bench(counts, threads=[threads] if threads else None, steps=steps, json_file=json_file,
              echo=typer.echo, first_step=first_step, schemes=schemes)


def main() -> None:
    """The console script: Ctrl-C outside a run's time loop ends quietly too (exit 130)."""
    try:
        app()
    except KeyboardInterrupt:
        err.print("interrupted", highlight=False)
        raise SystemExit(130) from None


if __name__ == "__main__":
    main()
