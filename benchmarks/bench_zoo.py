"""The zoo under today's defaults: the worst figures per kind, and the gates failed.

    python benchmarks/bench_zoo.py [--jobs N] [--no-visibility] [--json] [--only KIND...]
                                   [--per-kind N] [--seed S] [--control '{...}']

Runs every shot of ``tools/zoo.py`` in process, as ``shotkit check`` does but without
writing anything: ``load_shot_data -> compile_shot -> simulate -> measure`` (clearance,
motion, and the visible fraction of what ``check`` measures, the task targets, and of the
shot's own ``output.visibility``, segmented on the frames at the shot's fps), then the
summary (``sinks.summary``) and the
gates ``shotkit check`` applies to a shot without ``expect:``
(``check.expectations.evaluate(None, ...)``: whatever the defaults are when this runs).
Prints, per kind, the worst of its shots:

- ``acc`` m/s^2 and deg/s^2 (largest), ``jerk`` m/s^3 and deg/s^3 after the first
  0.2 s (``/work/shared/tools/motion_figures.py``'s figures, from ``sim.motion``);
- ``roll`` deg: the camera x axis against the world horizontal (``asin |x_z|``);
- ``chat`` reversals/s, ``zz`` zigzag steps (linear + angular), ``v0`` first-step m/s;
- ``vis<`` the largest share of frames in which a target the visibility gate holds is
  under 0.95 visible, ``vmin`` its least visible fraction, both on the frames the gate
  counts (``check.expectations.counted_frames``: a reveal left out; a target never
  0.95 visible counts 1);
- ``clr-s`` m: the least clearance minus the largest ``avoid_obstacles`` safety (0.1 by
  default; 0 without one);
- ``dist%``: the largest ``|r / d - 1|`` over the steps, for every ``keep_distance``
  (the moves' included: their ``d`` is the start's);
- ``conv``: shots converged, ``gates``: the failed gates and how many shots fail each.

Visibility renders two segmentations per frame and object under OpenGL, 1-3 s a shot
here: ``--no-visibility`` leaves it out (its gate then has no figure). ``--control``
sets a ``control:`` block in every shot: an experiment knob for choosing the defaults,
never a way to make the zoo pass. Prints the total wall time. Asserts nothing.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import zoo  # noqa: E402

#: The first steps (s) the jerk figure leaves out, as motion_figures.py does.
JERK_SETTLE = 0.2
VIS_BELOW = 0.95


def _num(x: Any) -> float | None:
    return float(x) if x is not None and np.isfinite(x) else None


def _roll_deg(T_wc: np.ndarray) -> np.ndarray:
    """Per step (n,), the camera x axis' angle (deg) to the world horizontal."""
    return np.degrees(np.arcsin(np.clip(np.abs(T_wc[:, 2, 0]), 0.0, 1.0)))


def _after(values: np.ndarray, first: int) -> float | None:
    v = values[first:]
    v = v[np.isfinite(v)]
    return float(v.max()) if v.size else None


def measure_shot(
    name: str, shot: dict[str, Any], visibility: bool, folder: Path | None = None
) -> dict[str, Any]:
    """Run one generated shot in process and return its figures (module docstring).

    ``folder`` is unused (the engine's task signature). Pure: ``shot`` is not modified.
    """
    from shotkit.api import compile_shot, load_shot_data, simulate
    from shotkit.api import visibility_targets as output_targets
    from shotkit.check.expectations import counted_frames, evaluate
    from shotkit.check.expectations import visibility_targets as expect_targets
    from shotkit.constraints.obstacles import ObstacleAvoidance
    from shotkit.errors import SolveError
    from shotkit.measure import MeasureOptions, measure
    from shotkit.scene.regions import unique
    from shotkit.sim.motion import motion_metrics
    from shotkit.sinks import OutputPlan, RenderJob, shot_summary
    from shotkit.tasks.secondary import KeepDistance

    t0 = time.perf_counter()
    loaded = load_shot_data(shot, name=f"{name}.yaml")
    plan = compile_shot(loaded)
    try:
        traj = simulate(plan)
    except SolveError as exc:  # check's "solved" gate: the run stopped
        row: dict[str, Any] = {key: None for key, *_ in COLUMNS}
        return {
            **row,
            "name": name,
            "converged": False,
            "gates_failed": ["solved"],
            "error": str(exc).splitlines()[0],
            "steps": 0,
            "seconds_sim": time.perf_counter() - t0,
            "seconds": time.perf_counter() - t0,
        }
    t_sim = time.perf_counter() - t0
    gate_targets = expect_targets(loaded.spec.expect, plan)  # what the gates measure
    targets = unique([*gate_targets, *output_targets(loaded)]) if visibility else ()
    out = loaded.spec.output
    measured = measure(traj, plan, MeasureOptions(visibility=targets))
    mt = measured.trajectory
    summary = shot_summary(
        RenderJob(
            trajectory=mt,
            plan=plan,
            outputs=OutputPlan(
                size=(plan.camera.width, plan.camera.height),
                visibility_threshold=out.visibility_threshold,
                clearance_threshold=out.clearance_threshold,
            ),
            frame_times=measured.frame_times,
            visibility=measured.visibility,
            source=f"{name}.yaml",
        )
    )
    gates = evaluate(None, plan, mt, summary)
    mo = summary["motion"]
    m = motion_metrics(traj)
    first = round(JERK_SETTLE / plan.dt) + 2  # motion_figures' jerk[k:] (jerk j at step j+2)
    share, vmin = None, None
    gated = {reg.name for reg in gate_targets}  # the gate's targets only
    for o, f in measured.visibility.items():
        if o not in gated:
            continue
        f = np.asarray(f)[np.isfinite(f)]
        keep = counted_frames(f, VIS_BELOW)  # the gate's frames (a reveal left out)
        if f.size and keep is None:  # never in sight: every frame is poor
            share = 1.0
            vmin = float(f.min()) if vmin is None else min(vmin, float(f.min()))
            continue
        f = f[keep] if keep is not None else f
        if f.size:
            s = float(np.mean(f < VIS_BELOW))
            share = s if share is None else max(share, s)
            vmin = float(f.min()) if vmin is None else min(vmin, float(f.min()))
    safety = max(
        [w.cost.safety for w in plan.secondary if isinstance(w.cost, ObstacleAvoidance)],
        default=0.0,
    )
    c = mt.metrics.get("clearance")
    clr = float(np.nanmin(c)) - safety if c is not None and np.isfinite(c).any() else None
    dist_err = None
    for w in plan.secondary:
        if isinstance(w.cost, KeepDistance) and w.cost.distance > 0:
            pts = np.array([w.cost.point(plan.world, t) for t in traj.t])
            r = np.linalg.norm(traj.T_wc[:, :3, 3] - pts, axis=1)
            e = float(np.max(np.abs(r / w.cost.distance - 1.0))) * 100.0
            dist_err = e if dist_err is None else max(dist_err, e)
    zz = mo["zigzag"]
    return {
        "name": name,
        "acc_linear": _num(mo["acc_linear"]["max"]),
        "acc_angular": _num(mo["acc_angular"]["max"]),
        "jerk_linear": _after(m["jerk_linear"], first),
        "jerk_angular": _after(m["jerk_angular"], first),
        "roll": float(_roll_deg(traj.T_wc).max()),
        "chatter": float(mo["chatter"]["per_s"]),
        "zigzag": int(zz["linear"] + zz["angular"]),
        "first_step": float(mo["first_step_speed"]["linear"]),
        "vis_share_below": share,
        "vis_min": vmin,
        "clearance_minus_safety": clr,
        "distance_error_pct": dist_err,
        "converged": bool(traj.converged),
        "gates_failed": [g.name for g in gates if not g.passed],
        "error": None,
        "steps": int(traj.n),
        "seconds_sim": t_sim,
        "seconds": time.perf_counter() - t0,
    }


#: The table's columns: (key, header, worst-of: max or min, format).
COLUMNS = (
    ("acc_linear", "acc m/s2", max, "{:.1f}"),
    ("acc_angular", "acc d/s2", max, "{:.0f}"),
    ("jerk_linear", "jerk m/s3", max, "{:.0f}"),
    ("jerk_angular", "jerk d/s3", max, "{:.0f}"),
    ("roll", "roll d", max, "{:.1f}"),
    ("chatter", "chat/s", max, "{:.2f}"),
    ("zigzag", "zz", max, "{:d}"),
    ("first_step", "v0 m/s", max, "{:.2f}"),
    ("vis_share_below", "vis<.95", max, "{:.2f}"),
    ("vis_min", "vmin", min, "{:.2f}"),
    ("clearance_minus_safety", "clr-s m", min, "{:.2f}"),
    ("distance_error_pct", "dist%", max, "{:.0f}"),
)


def worst(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Per kind: the worst of each figure over its shots, converged count, gates failed."""
    out: dict[str, Any] = {}
    for key, _, pick, _ in COLUMNS:
        vals = [r[key] for r in rows if r[key] is not None]
        out[key] = pick(vals) if vals else None
    out["converged"] = f"{sum(r['converged'] for r in rows)}/{len(rows)}"
    counts: dict[str, int] = {}
    for r in rows:
        for g in r["gates_failed"]:
            counts[g] = counts.get(g, 0) + 1
    out["gates_failed"] = counts
    return out


def table(per_kind: dict[str, dict[str, Any]]) -> str:
    """The per-kind table as aligned text."""
    head = ["kind", *[h for _, h, _, _ in COLUMNS], "conv", "gates failed (shots)"]
    lines = [head]
    for kind, w in per_kind.items():
        cells = [kind]
        for key, _, _, fmt in COLUMNS:
            cells.append("-" if w[key] is None else fmt.format(w[key]))
        cells.append(w["converged"])
        cells.append(", ".join(f"{g} x{n}" for g, n in sorted(w["gates_failed"].items())) or "-")
        lines.append(cells)
    widths = [max(len(row[i]) for row in lines) for i in range(len(head) - 1)]
    out = []
    for r in lines:
        cells = [
            c.rjust(wd) if i else c.ljust(wd)
            for i, (c, wd) in enumerate(zip(r[:-1], widths, strict=True))
        ]
        out.append("  ".join([*cells, r[-1]]))
    return "\n".join(out)


def run(shots: list[zoo.Generated], visibility: bool, jobs: int) -> list[dict[str, Any]]:
    """Figures of every shot, in the shots' order; ``jobs`` > 1 on a LocalEngine."""
    if jobs <= 1:
        return [measure_shot(g.name, g.shot, visibility) for g in shots]
    from shotkit.parallel import Task, run_tasks
    from shotkit.parallel.local import LocalEngine

    results: dict[int, dict[str, Any]] = {}

    def start(i: int) -> Task:
        g = shots[i]
        return Task(f"shot {g.name}", measure_shot, (g.name, g.shot, visibility))

    def finish(i: int, value: dict[str, Any]) -> None:
        results[i] = value

    with LocalEngine(jobs) as engine:
        run_tasks(engine, range(len(shots)), start, finish, lambda i, e: None)
    return [results[i] for i in range(len(shots))]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", "-j", type=int, default=1)
    ap.add_argument("--no-visibility", action="store_true", help="no segmentation (no GL)")
    ap.add_argument("--json", action="store_true", help="every shot's figures as JSON")
    ap.add_argument("--only", nargs="*", default=None, help="kinds to run (default: all)")
    ap.add_argument("--per-kind", type=int, default=zoo.PER_KIND)
    ap.add_argument("--seed", type=int, default=zoo.SEED)
    ap.add_argument(
        "--control",
        default=None,
        help="experiment knob: a JSON control block set in every shot, to try defaults",
    )
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    shots = zoo.generate(args.seed, args.per_kind)
    if args.only:
        unknown = set(args.only) - set(zoo.KINDS)
        if unknown:
            ap.error(f"unknown kinds {sorted(unknown)}; known: {list(zoo.KINDS)}")
        shots = [g for g in shots if g.kind in args.only]
    if args.control:
        control = json.loads(args.control)
        if not isinstance(control, dict):
            ap.error("--control: a JSON object, e.g. '{\"max_linear_accel\": 3}'")
        shots = [zoo.Generated(g.kind, g.name, {**g.shot, "control": control}) for g in shots]
    rows = run(shots, not args.no_visibility, args.jobs)
    per_kind: dict[str, dict[str, Any]] = {}
    for kind in dict.fromkeys(g.kind for g in shots):
        per_kind[kind] = worst([r for r, g in zip(rows, shots, strict=True) if g.kind == kind])
    wall = time.perf_counter() - t0
    if args.json:
        print(json.dumps({"shots": rows, "kinds": per_kind, "wall_s": wall}, indent=1))
    else:
        print(table(per_kind))
        for r in rows:
            if r["error"]:
                print(f"{r['name']}: {r['error']}")
        sims = [r["seconds_sim"] for r in rows]
        print(
            f"{len(rows)} shots, wall {wall:.1f} s (per shot: load+compile+simulate "
            f"{np.median(sims):.1f} s median, all {np.median([r['seconds'] for r in rows]):.1f} s)"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
