"""What every command shares: error reporting to stderr with the documented exit codes."""

from __future__ import annotations

import contextlib
import functools
import inspect
import sys
import warnings
from collections.abc import Callable, Iterator, Mapping
from typing import TYPE_CHECKING, Annotated, Any, TypeVar

import typer

from shotkit.errors import ShotkitError
from shotkit.limits import Limits
from shotkit.safeio import environment_error
from shotkit.signals import Interrupted, check_interrupt, handle_signals

if TYPE_CHECKING:
    from shotkit.parallel import Engine

F = TypeVar("F", bound=Callable[..., Any])


def report(lines: list[str]) -> None:
    for line in lines:
        print(line, file=sys.stderr)


def guarded(fn: F) -> F:
    """Turn ShotkitError into one-line messages on stderr and its exit code; SIGINT
    (Ctrl-C) into 130 and SIGTERM into 143, the shot in progress left unwritten."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        # Warnings (numpy's RuntimeWarnings of a diverging run, say) are held back: when
        # the command fails, its one-line error says what matters and they are dropped;
        # when it succeeds, they are shown as usual.
        with warnings.catch_warnings(record=True) as caught:  # the filters stay as they are
            try:
                with handle_signals():
                    result = fn(*args, **kwargs)
                    check_interrupt()  # a signal whose exception a finalizer swallowed
            except ShotkitError as exc:
                report(exc.lines())
                raise typer.Exit(exc.exit_code) from None
            except OSError as exc:
                # what the machine refused (a full disk, a name too long) where no
                # writer said it in its own words: the same one line, exit 2
                line = environment_error(exc)
                if line is None:
                    raise
                report([line])
                raise typer.Exit(2) from None
            except KeyboardInterrupt as exc:
                code = exc.exit_code if isinstance(exc, Interrupted) else 130
                what = "terminated" if code == 143 else "interrupted"
                print(f"shotkit: {what}; the shot in progress was not written", file=sys.stderr)
                raise typer.Exit(code) from None
        for w in caught:
            warnings.showwarning(w.message, w.category, w.filename, w.lineno, w.file, w.line)
        return result

    return wrapper  # type: ignore[return-value]


_DEFAULT = Limits()
MaxSteps = Annotated[
    int,
    typer.Option("--max-steps", min=1, help="refuse shots with more control steps than this"),
]
MaxFrames = Annotated[
    int, typer.Option("--max-frames", min=1, help="refuse shots with more frames than this")
]
MaxYamlMb = Annotated[
    float, typer.Option("--max-yaml-mb", min=0.001, help="largest shot or scene file (MiB)")
]
MaxMeshMb = Annotated[
    float, typer.Option("--max-mesh-mb", min=0.001, help="largest mesh file (MiB)")
]
MaxPixels = Annotated[
    int,
    typer.Option(
        "--max-pixels",
        min=1,
        help="refuse shots that render more pixels than this (frames x size, lighting images)",
    ),
]
MaxPlanCandidates = Annotated[
    int,
    typer.Option(
        "--max-plan-candidates",
        min=1,
        help="refuse a follow_plan with more candidate positions per layer (angles x rings)",
    ),
]
MaxPlanSamples = Annotated[
    int,
    typer.Option(
        "--max-plan-samples",
        min=1,
        help="refuse a follow_plan with more time samples (its layers, its guide's samples)",
    ),
]
MaxPlanWork = Annotated[
    int,
    typer.Option(
        "--max-plan-work",
        min=1,
        help="refuse a follow_plan scoring more transitions (layers x candidates^2)",
    ),
]
MaxOcclusionWork = Annotated[
    int,
    typer.Option(
        "--max-occlusion-work",
        min=1,
        help="refuse a predict_occlusions making more sample tests"
        " (steps x targets x occluders x samples)",
    ),
]
DEFAULT_MAX_PIXELS = _DEFAULT.max_pixels
DEFAULT_MAX_OCCLUSION_WORK = _DEFAULT.max_occlusion_work
DEFAULT_MAX_PLAN_CANDIDATES = _DEFAULT.max_plan_candidates
DEFAULT_MAX_PLAN_SAMPLES = _DEFAULT.max_plan_samples
DEFAULT_MAX_PLAN_WORK = _DEFAULT.max_plan_work
DEFAULT_MAX_STEPS = _DEFAULT.max_steps
DEFAULT_MAX_FRAMES = _DEFAULT.max_frames
DEFAULT_MAX_YAML_MB = _DEFAULT.max_yaml_bytes / 2**20
DEFAULT_MAX_MESH_MB = _DEFAULT.max_mesh_bytes / 2**20


@contextlib.contextmanager
def engine(jobs: int | None, scheduler: str | None) -> Iterator[Engine | None]:
    """The engine of ``--jobs`` / ``--scheduler`` for the block (None: this process);
    its workers are stopped on leaving (at once on an error or a signal)."""
    from shotkit.parallel import make_engine  # start-up: --help loads no engine

    made = make_engine(jobs, scheduler)
    if made is None:
        yield None
        return
    with made:
        yield made


def make_limits(params: Mapping[str, Any]) -> Limits:
    """The ``Limits`` of a command's ``--max-*`` option values, by option name."""
    return Limits(
        max_steps=params["max_steps"],
        max_frames=params["max_frames"],
        max_yaml_bytes=round(params["max_yaml_mb"] * 2**20),
        max_mesh_bytes=round(params["max_mesh_mb"] * 2**20),
        max_pixels=params["max_pixels"],
        max_plan_candidates=params["max_plan_candidates"],
        max_plan_samples=params["max_plan_samples"],
        max_plan_work=params["max_plan_work"],
        max_occlusion_work=params["max_occlusion_work"],
    )


#: The ``--max-*`` options: (parameter name, option type, default), in --help's order.
LIMIT_OPTIONS: tuple[tuple[str, Any, Any], ...] = (
    ("max_steps", MaxSteps, DEFAULT_MAX_STEPS),
    ("max_frames", MaxFrames, DEFAULT_MAX_FRAMES),
    ("max_yaml_mb", MaxYamlMb, DEFAULT_MAX_YAML_MB),
    ("max_mesh_mb", MaxMeshMb, DEFAULT_MAX_MESH_MB),
    ("max_pixels", MaxPixels, DEFAULT_MAX_PIXELS),
    ("max_plan_candidates", MaxPlanCandidates, DEFAULT_MAX_PLAN_CANDIDATES),
    ("max_plan_samples", MaxPlanSamples, DEFAULT_MAX_PLAN_SAMPLES),
    ("max_plan_work", MaxPlanWork, DEFAULT_MAX_PLAN_WORK),
    ("max_occlusion_work", MaxOcclusionWork, DEFAULT_MAX_OCCLUSION_WORK),
)


def with_limits(command: Callable[..., Any]) -> Callable[..., Any]:
    """The command, with the ``--max-*`` options added after its own and handed to it
    as one ``limits: Limits`` argument (its last parameter).

    typer reads the options from the returned function's signature; one table
    (:data:`LIMIT_OPTIONS`) serves every command that takes them.
    """
    sig = inspect.signature(command, eval_str=True)
    own = [p for p in sig.parameters.values() if p.name != "limits"]
    added = [
        inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=default, annotation=tp)
        for name, tp, default in LIMIT_OPTIONS
    ]

    @functools.wraps(command)
    def run(*args: Any, **kwargs: Any) -> Any:
        values = {name: kwargs.pop(name) for name, _, _ in LIMIT_OPTIONS}
        return command(*args, limits=make_limits(values), **kwargs)

    params = [*own, *added]
    run.__signature__ = sig.replace(parameters=params)  # type: ignore[attr-defined]
    run.__annotations__ = {p.name: p.annotation for p in params}
    run.__annotations__["return"] = sig.return_annotation
    return run


Jobs = Annotated[
    int | None,
    typer.Option(
        "--jobs",
        "-j",
        min=1,
        max=64,
        help="worker processes: several shots run side by side, one shot's frames in chunks",
    ),
]
Scheduler = Annotated[
    str | None,
    typer.Option(
        "--scheduler",
        envvar="SHOTKIT_SCHEDULER",
        help="run on a Dask cluster: its scheduler's address, tcp://HOST:PORT"
        " (needs shotkit\\[dask])",  # \\[: a bracket, not rich markup
        metavar="tcp://HOST:PORT",
    ),
]
