"""The report page: plain HTML and CSS, every text escaped, no script, no timestamp.

Verdicts come from ``check.json`` only (``shotkit check``). A folder without one is
shown as *not checked*: the thresholds in ``summary.json`` say what the summary counts
(frames under a visibility, steps under a clearance), not what a shot must meet, so
the page shows the figures beside their thresholds and marks a count that is not zero,
without calling it a failure.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Callable, Iterable
from dataclasses import replace
from html import escape
from pathlib import Path
from typing import Any
from urllib.parse import quote

from shotkit.edit.score import TERMS
from shotkit.report.collect import SeqEntry, SequenceRun, ShotRun, Suite, is_image
from shotkit.report.thumbs import contact_indices, frame_at, thumbnail

__all__ = ["GENERATOR", "render_page"]

#: The generator ``<meta>`` of every report: a file that has it may be overwritten.
GENERATOR = "shotkit report"

_UNDER = ' class="under"'
_ARROW = " \u2192 "
_DOT = " \u00b7 "
_WORDS = {"pass": "PASS", "fail": "FAIL", "unchecked": "NOT CHECKED"}
Progress = Callable[[str], None] | None

_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0;
 color:#1f2328;background:#fff;line-height:1.4}
header,section{padding:12px 24px;border-bottom:1px solid #d0d7de}
h1{font-size:1.5em;margin:.2em 0}h2{font-size:1.3em;margin:.3em 0}
h3{font-size:1.05em;margin:1em 0 .4em}
table{border-collapse:collapse;font-size:.92em}
th,td{border:1px solid #d0d7de;padding:3px 8px;text-align:left;vertical-align:top}
th{background:#f6f8fa}td.num{text-align:right;font-variant-numeric:tabular-nums}
.badge{display:inline-block;min-width:4.5em;text-align:center;font-weight:700;
 padding:2px 10px;border-radius:4px;color:#fff;font-size:.9em}
.badge.pass{background:#1a7f37}.badge.fail{background:#d1242f}
.badge.unchecked{background:#6e7781}
h2 .badge{font-size:.75em;vertical-align:middle}
tr.under td{background:#fff8c5}
.meta{color:#57606a;font-size:.9em;margin:.2em 0}
nav.shotnav{font-size:.9em;margin-bottom:.4em}nav.shotnav a{margin-right:1.2em}
.sheet{display:grid;grid-template-columns:repeat(4,minmax(0,1fr));max-width:1400px;gap:8px}
.sheet figure,.plots figure{margin:0}
.sheet img{width:100%;height:auto;display:block;border:1px solid #d0d7de}
.plots{display:grid;grid-template-columns:repeat(auto-fill,minmax(380px,1fr));gap:12px}
.plots img{width:100%;height:auto;display:block;border:1px solid #d0d7de}
figcaption{font-size:.8em;color:#57606a}
video{max-width:100%}
.note{color:#57606a;font-style:italic}
"""


def _fmt(value: Any) -> str:
    """A figure as text: 4 significant digits, integers whole, None as a dash."""
    if value is None:
        return "\u2014"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            return str(value)
        if value == 0.0:
            return "0"
        return f"{value:.4g}"
    return str(value)


def _e(value: Any) -> str:
    return escape(_fmt(value), quote=True)


def _get(data: Any, *keys: str) -> Any:
    for k in keys:
        if not isinstance(data, dict):
            return None
        data = data.get(k)
    return data


def _dict(value: Any) -> dict[str, Any]:
    return value if isinstance(value, dict) else {}


def _badge(verdict: str) -> str:
    return f'<span class="badge {verdict}">{_WORDS[verdict]}</span>'


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]+", "-", text).strip("-") or "shot"


def _href(path: Path, base: Path) -> str:
    """``path`` relative to the report's folder ``base``, as a URL (escaped for HTML)."""
    rel = Path(os.path.relpath(path, base)).as_posix()
    return escape(quote(rel, safe="/"), quote=True)


# --------------------------------------------------------------------------- figures

Row = tuple[str, str, str, bool]  # quantity, value, threshold, under (highlighted)


class _Rows:
    """The rows of the figures table, added in the order they show."""

    def __init__(self) -> None:
        self.rows: list[Row] = []

    def add(self, label: str, value: Any, threshold: Any = None, under: bool = False) -> None:
        """Add a row.

        Parameters
        ----------
        label : str
            The quantity, with its unit.
        value : Any
            The figure (``_fmt``: a number, a flag, None as a dash, or text).
        threshold : Any, optional
            What the figure is counted against, as text (None: an empty cell).
        under : bool
            Highlight the row (a count that is not zero).
        """
        self.rows.append((label, _fmt(value), "" if threshold is None else str(threshold), under))


def _converged_cells(s: dict[str, Any]) -> str:
    """The index's converged and final-error cells: ``measured`` and a dash for a camera
    made elsewhere (no task)."""
    if _dict(s.get("camera_path")):
        return '<td>measured</td><td class="num">\u2014</td>'
    return f'<td>{_e(s.get("converged"))}</td><td class="num">{_e(s.get("final_error"))}</td>'


def _run_rows(rows: _Rows, s: dict[str, Any]) -> None:
    """The loop's figures: steps, time, convergence, errors, rank, conditioning, frames."""
    rows.add("steps", s.get("steps"))
    rows.add("simulated time (s)", s.get("simulated_time"))
    path = _dict(s.get("camera_path"))
    if path:  # a camera made elsewhere: no task to converge, no image error
        rows.add("camera measured", path.get("source"))
    else:
        rows.add("converged", s.get("converged"))
        rows.add("initial error", s.get("initial_error"))
        rows.add("final error", s.get("final_error"))
    if s.get("rank_min") is not None:
        rows.add("rank (min / max)", f"{_fmt(s.get('rank_min'))} / {_fmt(s.get('rank_max'))}")
    rows.add("conditioning (max)", s.get("cond_max"))
    size = s.get("size")
    size_text = f"{size[0]}x{size[1]}" if isinstance(size, list) and len(size) == 2 else None
    rows.add("frames", f"{_fmt(s.get('frames'))} at {_fmt(s.get('fps'))} fps, {_fmt(size_text)}")


def _visibility_rows(rows: _Rows, s: dict[str, Any]) -> None:
    """Per target (by name): the least and mean visibility, the frames under its threshold."""
    vis = _dict(s.get("visibility"))
    for target in sorted(vis):
        v = vis[target]
        thr = _get(v, "threshold")
        under = _get(v, "frames_under")
        rows.add(f"visibility of {target}: min", _get(v, "min"), f">= {_fmt(thr)} counted")
        rows.add(f"visibility of {target}: mean", _get(v, "mean"))
        rows.add(
            f"visibility of {target}: frames under {_fmt(thr)}",
            f"{_fmt(under)} of {_fmt(_get(v, 'frames'))}",
            under=bool(under),
        )


def _clearance_rows(rows: _Rows, s: dict[str, Any]) -> None:
    """The least clearance (m) and the steps under its threshold, when there is one."""
    c = s.get("clearance")
    if isinstance(c, dict) and c.get("min") is not None:
        thr = c.get("threshold")
        rows.add("clearance: min (m)", c.get("min"), f">= {_fmt(thr)} m counted")
        rows.add(
            f"clearance: steps under {_fmt(thr)} m",
            c.get("steps_under"),
            under=bool(c.get("steps_under")),
        )


def _motion_rows(rows: _Rows, s: dict[str, Any]) -> None:
    """The camera's motion: accelerations and jerks (max, p99), chatter, zigzag steps
    and the first step's speed, when the summary has them."""
    m = s.get("motion")
    if isinstance(m, dict) and _get(m, "acc_linear", "max") is not None:
        for key, label, unit in (
            ("acc_linear", "acceleration, linear", "m/s^2"),
            ("acc_angular", "acceleration, angular", "deg/s^2"),
            ("jerk_linear", "jerk, linear", "m/s^3"),
            ("jerk_angular", "jerk, angular", "deg/s^3"),
        ):
            rows.add(
                f"{label} ({unit}): max / p99",
                f"{_fmt(_get(m, key, 'max'))} / {_fmt(_get(m, key, 'p99'))}",
            )
        rows.add(
            "chatter (reversals/s)",
            _get(m, "chatter", "per_s"),
            f"reversals over {_fmt(_get(m, 'chatter', 'threshold'))}",
            under=bool(_get(m, "chatter", "per_s")),
        )
        z = m.get("zigzag")
        if isinstance(z, dict):
            rows.add(
                "zigzag steps: linear / angular",
                f"{_fmt(z.get('linear'))} / {_fmt(z.get('angular'))}",
                f"over {_fmt(_get(z, 'thresholds', 'linear'))} m/s^2 /"
                f" {_fmt(_get(z, 'thresholds', 'angular'))} deg/s^2",
                under=bool(z.get("linear") or z.get("angular")),
            )
        rows.add(
            "first step speed: linear (m/s) / angular (deg/s)",
            f"{_fmt(_get(m, 'first_step_speed', 'linear'))} /"
            f" {_fmt(_get(m, 'first_step_speed', 'angular'))}",
        )


def _lens_rows(rows: _Rows, s: dict[str, Any]) -> None:
    """The field of view (deg) along the shot and the lens's focal length and f-stop."""
    fov = s.get("fov")
    if isinstance(fov, dict):
        rows.add(
            "vertical fov (deg): initial / min / max / final",
            " / ".join(_fmt(fov.get(k)) for k in ("initial", "min", "max", "final")),
        )
    lens = s.get("lens")
    if isinstance(lens, dict):
        rows.add(
            "lens: focal length (mm), f-stop",
            f"{_fmt(lens.get('focal_length_mm'))}, f/{_fmt(lens.get('f_stop'))}",
        )


def _stall_rows(rows: _Rows, s: dict[str, Any]) -> None:
    """Per guide (by name): whether it stalled and its largest lag (m)."""
    stall = s.get("stall")
    if isinstance(stall, dict):
        guides = _dict(stall.get("guides"))
        for name in sorted(guides):
            g = guides[name]
            rows.add(
                f"guide {name}: stalled, max lag (m)",
                f"{_fmt(_get(g, 'stalled'))}, {_fmt(_get(g, 'max_lag'))}",
                f"stall over {_fmt(_get(g, 'stall_lag'))} m",
                under=bool(_get(g, "stalled")),
            )


def _summary_rows(s: dict[str, Any]) -> list[Row]:
    """The figures of ``summary.json`` worth a line, with their thresholds."""
    rows = _Rows()
    _run_rows(rows, s)
    _visibility_rows(rows, s)
    _clearance_rows(rows, s)
    _motion_rows(rows, s)
    _lens_rows(rows, s)
    _stall_rows(rows, s)
    return rows.rows


def _table(head: Iterable[str], body: str, cls: str = "") -> str:
    th = "".join(f"<th>{escape(h)}</th>" for h in head)
    c = f' class="{cls}"' if cls else ""
    return f"<table{c}><thead><tr>{th}</tr></thead><tbody>\n{body}</tbody></table>\n"


def _figures(run: ShotRun) -> str:
    if run.summary is None:
        return '<p class="note">no summary.json in this folder</p>\n'
    body = "".join(
        f"<tr{_UNDER if under else ''}><td>{escape(label)}</td>"
        f'<td class="num">{escape(value)}</td><td>{escape(thr)}</td></tr>\n'
        for label, value, thr, under in _summary_rows(run.summary)
    )
    return _table(("quantity", "value", "threshold"), body, "figures")


def _all_series(run: ShotRun) -> str:
    """Every cost and metric of the summary (min, max, final), folded away."""
    s = run.summary or {}
    body = ""
    for group in ("costs", "metrics"):
        d = _dict(s.get(group))
        for name in sorted(d):
            v = d[name]
            body += (
                f"<tr><td>{escape(group[:-1])}</td><td>{escape(name)}</td>"
                + "".join(f'<td class="num">{_e(_get(v, k))}</td>' for k in ("min", "max", "final"))
                + "</tr>\n"
            )
    if not body:
        return ""
    return (
        "<details><summary>every cost and metric (min, max, final)</summary>\n"
        + _table(("kind", "name", "min", "max", "final"), body)
        + "</details>\n"
    )


# --------------------------------------------------------------------------- checks


def _checks(run: ShotRun, base: Path) -> str:
    c = run.check
    if c is None:
        return (
            '<p class="note">not checked: no check.json in this folder (shotkit check'
            " writes one); the figures below are not verdicts</p>\n"
        )
    out = ""
    listed = c.get("checks")
    checks: list[Any] = listed if isinstance(listed, list) else []
    failed = sum(1 for k in checks if isinstance(k, dict) and k.get("passed") is not True)
    out += f'<p class="counts">{len(checks)} checks, {failed} failed</p>\n'
    file = c.get("file")
    body = ""
    for k in checks:
        if not isinstance(k, dict):
            continue
        verdict = "pass" if k.get("passed") is True else "fail"
        where = ""
        if k.get("line") is not None:
            where = f"{file}:{k['line']}" if file else f"line {k['line']}"
        body += (
            f'<tr class="check {verdict}"><td>{_e(k.get("name"))}</td>'
            f'<td class="num">{_e(k.get("figure"))}</td><td>{_e(k.get("threshold"))}</td>'
            f"<td>{_badge(verdict)}</td><td>{_e(k.get('message') or '')}</td>"
            f"<td>{escape(where)}</td></tr>\n"
        )
    if body:
        out += _table(("check", "figure", "threshold", "verdict", "message", "where"), body)
    g = c.get("golden")
    if isinstance(g, dict):
        verdict = "pass" if g.get("passed") is True else "fail"
        out += (
            f'<p class="golden">golden trajectory: {_badge(verdict)} max position error'
            f" {_e(g.get('max_position_error_m'))} m, max angle error"
            f" {_e(g.get('max_angle_error_deg'))} deg</p>\n"
        )
    if run.artifacts or run.missing_artifacts:
        out += "<h3>Check artifacts</h3>\n"
        figs = []
        for path in run.artifacts:
            rel = path.relative_to(run.folder).as_posix()
            href = _href(path, base)
            inner = f'<img src="{href}" alt="{escape(rel)}">' if is_image(path) else escape(rel)
            cap = f"<figcaption>{escape(rel)}</figcaption>"
            figs.append(f'<figure><a href="{href}">{inner}</a>{cap}</figure>')
        if figs:
            out += '<div class="plots">' + "\n".join(figs) + "</div>\n"
        for rel in run.missing_artifacts:
            out += f'<p class="note">artifact missing: {escape(rel)}</p>\n'
    return out


# --------------------------------------------------------------------------- frames, plots


def _sheet(run: ShotRun, base: Path, n: int, width: int, t0: float = 0.0) -> str:
    if not run.frames:
        return '<p class="note">no frames (rendered with --no-frames, or none in the shot)</p>\n'
    fps = _get(run.summary, "fps")
    figs = []
    for i in contact_indices(len(run.frames), n):
        path = run.frames[i]
        number = path.stem.rsplit("_", 1)[-1]
        label = f"frame {int(number)}" if number.isdigit() else path.stem
        if isinstance(fps, (int, float)) and fps > 0 and number.isdigit():
            label += f" \u00b7 {t0 + int(number) / fps:.2f} s"
        thumb = thumbnail(path, width)
        if thumb is None:
            inner = f'<span class="note">unreadable: {escape(path.name)}</span>'
        else:
            uri, w, h = thumb
            inner = f'<img src="{uri}" width="{w}" height="{h}" alt="{escape(label)}">'
        figs.append(
            f'<figure><a href="{_href(path, base)}">{inner}</a>'
            f"<figcaption>{escape(label)}</figcaption></figure>"
        )
    head = f'<p class="meta">{len(figs)} of {len(run.frames)} frames</p>\n'
    return head + '<div class="sheet">\n' + "\n".join(figs) + "\n</div>\n"


def _plots(run: ShotRun, base: Path) -> str:
    if not run.plots:
        return '<p class="note">no plots (rendered with --no-plots?)</p>\n'
    figs = [
        f'<figure><a href="{_href(p, base)}"><img src="{_href(p, base)}" alt="{escape(p.stem)}">'
        f"</a><figcaption>{escape(p.name)}</figcaption></figure>"
        for p in run.plots
    ]
    return '<div class="plots">\n' + "\n".join(figs) + "\n</div>\n"


def _videos(run: ShotRun, base: Path) -> str:
    if not run.videos:
        return ""
    out = "<h3>Video</h3>\n"
    for v in run.videos:
        out += (
            f'<video src="{_href(v, base)}" controls preload="metadata"></video>'
            f'<p class="meta"><a href="{_href(v, base)}">{escape(v.name)}</a></p>\n'
        )
    return out


# --------------------------------------------------------------------------- sequences

_SEQ_CSS = """
.timeline{max-width:1400px;margin:.4em 0 1em}
.tl-track{display:flex;align-items:stretch}
.tl-block{flex:0 0 auto;box-sizing:border-box;min-width:0;overflow:hidden;padding:4px;
 border:1px solid #8c959f;border-radius:4px;background:#f6f8fa;color:inherit;
 text-decoration:none;font-size:.85em}
.tl-block img{width:100%;height:140px;object-fit:contain;display:block;margin-bottom:3px;
 background:#eaeef2}
.tl-block span{display:block;white-space:nowrap;overflow:hidden;text-overflow:ellipsis}
.tl-name{font-weight:700}.tl-block.transition{border-left:4px solid #8250df}
.tl-joins{position:relative;height:20px;margin-top:3px}
.tl-trans{position:absolute;top:0;height:18px;box-sizing:border-box;overflow:hidden;
 white-space:nowrap;text-align:center;font-size:.75em;border:1px solid #8250df;
 border-radius:3px;background:repeating-linear-gradient(45deg,#e8d8ff 0 6px,#f5eeff 6px 12px)}
.tl-cut{position:absolute;top:0;height:18px;border-left:2px solid #1f2328;font-size:.75em;
 padding-left:3px;white-space:nowrap}
.tl-axis{position:relative;height:1.3em;font-size:.75em;color:#57606a;
 border-top:1px solid #8c959f}
.tl-axis span{position:absolute;transform:translateX(-50%);white-space:nowrap}
.tl-axis span.first{transform:none}.tl-axis span.last{transform:translateX(-100%)}
.badge.ok{background:#1a7f37}.badge.failed{background:#d1242f}.badge.chosen{background:#0969da}
.badge.rejected{background:#eaeef2;color:#57606a}
tr.chosen td{background:#dafbe1}tr.rejected td{color:#57606a}
tr.failed td{background:#ffebe9}tr.failed.gated td{background:#ffcecb;font-weight:600}
td.neg{background:#ffcecb;font-weight:600}
h4{font-size:.95em;margin:.9em 0 .3em}table.sequences{margin-top:.6em}
"""
#: Labels of the transitions' known figures (the others show by their key).
_TRANSITION_LABELS = {
    ("framing", "off_linear_px"): "framing off the linear interpolation (px)",
    ("framing", "ramp_error"): "ramp error",
    ("clearance", "servoed"): "clearance, servoed (m)",
    ("clearance", "naive_blend"): "clearance, naive pose blend (m)",
    ("clearance", "naive_blend_at"): "naive blend's least at (s)",
}


def _tag(cls: str, word: str) -> str:
    return f'<span class="badge {cls}">{escape(word)}</span>'


def _seconds(value: float | None) -> str:
    return "\u2014" if value is None else f"{value:.2f}"


def _span(seq: SequenceRun) -> tuple[float, float]:
    """The timeline's first and last time (s) and its length (never 0)."""
    times = [t for e in seq.entries for t in (e.start, e.end)]
    for t in seq.transitions:
        if t.start is not None:
            times += [t.start, t.start + (t.duration or 0.0)]
    if not times:
        return 0.0, 1.0
    lo, hi = min(times), max(times)
    return lo, (hi - lo) if hi > lo else 1.0


def _pct(value: float, lo: float, span: float) -> str:
    return f"{100.0 * (value - lo) / span:.3f}%"


def _block(entry: SeqEntry, left: str, width: str, href: str, thumb: int) -> str:
    """One entry of the timeline: the chosen run's frame at mid-interval, name, times."""
    mid = 0.5 * (entry.start + entry.end)
    path = frame_at(entry.frame_files, mid, entry.t0, entry.fps)
    made = None if path is None else thumbnail(path, thumb)
    if made is None:
        img = '<span class="note">no frames</span>'
    else:
        uri, w, h = made
        alt = f"{entry.name} at {mid:.2f} s"
        img = f'<img src="{uri}" width="{w}" height="{h}" alt="{escape(alt)}">'
    join = "cut" if entry.join == "cut" else f"transition {entry.transition:.2f} s"
    text = (
        f'<span class="tl-name">{escape(entry.name)}</span>'
        f'<span class="tl-shot">{escape(entry.chosen or chr(0x2014))}</span>'
        f'<span class="tl-time">{entry.start:.2f}\u2013{entry.end:.2f} s{_DOT}{escape(join)}</span>'
    )
    cls = "tl-block transition" if entry.join == "transition" else "tl-block cut"
    style = f"margin-left:{left};width:{width}"
    attrs = f'class="{cls}" style="{style}" data-entry="{escape(entry.name, quote=True)}"'
    if href:
        return f'<a href="{href}" {attrs}>{img}{text}</a>\n'
    return f"<div {attrs}>{img}{text}</div>\n"


def _joins(seq: SequenceRun, lo: float, span: float) -> str:
    """The row under the blocks: a tick per cut, a band per transition across its join."""
    out = ""
    into = {t.entry: t for t in seq.transitions}
    for i, e in enumerate(seq.entries):
        if i == 0:
            continue
        t = into.get(e.name)
        if e.join == "transition" or t is not None:
            d = (t.duration if t and t.duration is not None else None) or e.transition
            start = t.start if t and t.start is not None else e.start - 0.5 * d
            title = f"transition into {e.name}: {d:.2f} s from {start:.2f} s"
            out += (
                f'<div class="tl-trans" style="left:{_pct(start, lo, span)};'
                f'width:{_pct(start + d, start, span)}" title="{escape(title, quote=True)}">'
                f"{escape(f'transition {d:.2f} s')}</div>\n"
            )
        else:
            out += (
                f'<div class="tl-cut" style="left:{_pct(e.start, lo, span)}"'
                f' title="cut at {e.start:.2f} s">cut</div>\n'
            )
    return '<div class="tl-joins">\n' + out + "</div>\n"


def _axis(seq: SequenceRun, lo: float, span: float) -> str:
    marks = sorted({lo, lo + span} | {e.start for e in seq.entries} | {e.end for e in seq.entries})
    out = []
    for i, t in enumerate(marks):
        cls = ' class="first"' if i == 0 else ' class="last"' if i == len(marks) - 1 else ""
        out.append(f'<span{cls} style="left:{_pct(t, lo, span)}">{t:.2f} s</span>')
    return '<div class="tl-axis">' + "".join(out) + "</div>\n"


def _timeline(seq: SequenceRun, links: dict[Path, str], width: int) -> str:
    """The edit as a bar: one block per entry, as wide as its interval."""
    if not seq.entries:
        return '<p class="note">the edit has no entries</p>\n'
    lo, span = _span(seq)
    blocks, end = [], lo
    for e in sorted(seq.entries, key=lambda e: (e.start, e.end)):
        gap, wide = _pct(e.start, end, span), _pct(e.end, e.start, span)
        href = links.get(e.run, "") if e.run is not None else ""
        blocks.append(_block(e, gap, wide, href, width))
        end = e.end
    return (
        '<div class="timeline">\n<div class="tl-track">\n'
        + "".join(blocks)
        + "</div>\n"
        + _joins(seq, lo, span)
        + _axis(seq, lo, span)
        + "</div>\n"
    )


def _term_keys(entry: SeqEntry) -> list[str]:
    """The score's terms: shotkit's own in their order (:data:`TERMS`), then the others
    by name (``sequence.json`` sorts its keys)."""
    named = set(entry.weights) | {k for c in entry.candidates for k in c.terms}
    return [k for k in TERMS if k in named] + sorted(named - set(TERMS))


def _score_table(entry: SeqEntry, links: dict[str, str]) -> str:
    """Every candidate of one entry: chosen or rejected, its total and its terms."""
    keys = _term_keys(entry)
    body = ""
    for c in entry.candidates:
        verdict = "chosen" if c.chosen else "rejected"
        name = escape(c.name)
        if c.name in links:
            name = f'<a href="{links[c.name]}">{name}</a>'
        body += (
            f'<tr class="candidate {verdict}"><td>{name}</td>'
            f"<td>{_tag(verdict, verdict.upper())}</td>"
            f'<td class="num">{_e(c.total)}</td>'
            + "".join(f'<td class="num">{_e(c.terms.get(k))}</td>' for k in keys)
            + f"<td>{escape(c.location)}</td></tr>\n"
        )
    head = ["candidate", "verdict", "total", *keys, "where"]
    out = _table(head, body, "scores")
    figs = list(dict.fromkeys(k for c in entry.candidates for k in c.figures))
    if figs:
        rows = "".join(
            f"<tr><td>{escape(c.name)}</td>"
            + "".join(f'<td class="num">{_e(c.figures.get(k))}</td>' for k in figs)
            + "</tr>\n"
            for c in entry.candidates
        )
        out += (
            "<details><summary>the figures behind the terms</summary>\n"
            + _table(["candidate", *figs], rows)
            + "</details>\n"
        )
    return out


def _scores(seq: SequenceRun, links: dict[str, str]) -> str:
    out = ""
    for e in seq.entries:
        if not e.candidates:
            continue
        rejected = sum(1 for c in e.candidates if not c.chosen)
        out += (
            f"<h4>{escape(e.name)}{_DOT}{e.start:.2f}\u2013{e.end:.2f} s{_DOT}"
            f"{len(e.candidates)} candidates, {rejected} rejected</h4>\n"
        )
        if e.weights:
            w = ", ".join(f"{k} {_fmt(e.weights[k])}" for k in _term_keys(e) if k in e.weights)
            out += f'<p class="meta">weights: {escape(w)}</p>\n'
        out += _score_table(e, links)
    return out or '<p class="note">no entry was scored (one candidate each)</p>\n'


def _continuity(seq: SequenceRun) -> str:
    """The continuity verdicts across the cuts; the failed ones highlighted."""
    if not seq.continuity:
        return '<p class="note">no continuity verdicts</p>\n'
    failed = seq.failed
    gated = sum(1 for v in failed if v.gated)
    body = ""
    for v in seq.continuity:
        word = "ok" if v.ok else "failed"
        cls = f"verdict {word}" + (" gated" if v.gated else "")
        figure = _fmt(v.figure) + (f" {v.unit}" if v.unit and v.figure is not None else "")
        body += (
            f'<tr class="{cls}"><td>{escape(v.rule)}</td><td>{_tag(word, word.upper())}</td>'
            f"<td>{_e(v.gated)}</td>"
            f'<td class="num">{escape(_seconds(v.time))}</td>'
            f'<td class="num">{escape(figure)}</td><td>{_e(v.threshold)}</td>'
            f"<td>{escape(_ARROW.join(v.shots))}</td><td>{_e(v.subject)}</td>"
            f"<td>{escape(v.message)}</td></tr>\n"
        )
    head = ("rule", "verdict", "gated", "time (s)", "figure", "threshold", "cut", "subject")
    return (
        f'<p class="counts">{len(seq.continuity)} verdicts, {len(failed)} failed'
        f" ({gated} gated)</p>\n" + _table((*head, "message"), body, "continuity")
    )


def _transitions(seq: SequenceRun) -> str:
    """The servoed transitions' figures: framing against the linear interpolation,
    clearance against a naive pose blend (a clearance under 0 is inside an obstacle)."""
    if not seq.transitions:
        return '<p class="note">no transitions (every join is a cut)</p>\n'
    cols = [k for k in _TRANSITION_LABELS if any(k[1] in getattr(t, k[0]) for t in seq.transitions)]
    for group in ("framing", "clearance"):
        for t in seq.transitions:
            cols += [(group, k) for k in getattr(t, group) if (group, k) not in cols]
    body = ""
    for t in seq.transitions:
        cells = ""
        for group, key in cols:
            value = getattr(t, group).get(key)
            neg = group == "clearance" and key != "naive_blend_at" and (value or 0.0) < 0.0
            cells += f'<td class="{"num neg" if neg else "num"}">{_e(value)}</td>'
        body += (
            f"<tr><td>{escape(t.entry)}</td><td>{escape(t.source)}</td>"
            f'<td class="num">{escape(_seconds(t.start))}</td>'
            f'<td class="num">{escape(_seconds(t.duration))}</td>{cells}</tr>\n'
        )
    head = ["into", "from", "start (s)", "duration (s)"]
    head += [_TRANSITION_LABELS.get(c, f"{c[0]}: {c[1]}") for c in cols]
    note = '<p class="meta">a clearance under 0 m is inside an obstacle (highlighted)</p>\n'
    return _table(head, body, "transitions") + note


def _edit_files(seq: SequenceRun, base: Path) -> str:
    """The cut sequence's video (MP4 played, GIF shown) and the edit's files, linked."""
    out = ""
    for v in seq.videos:
        href = _href(v, base)
        if v.suffix == ".gif":
            out += f'<img src="{href}" alt="the cut sequence" style="max-width:100%">'
        else:
            out += f'<video src="{href}" controls preload="metadata"></video>'
        out += f'<p class="meta"><a href="{href}">{escape(v.name)}</a></p>\n'
    if not seq.videos:
        out += '<p class="note">no video of the cut (rendered without frames?)</p>\n'
    if seq.files:
        links = _DOT.join(f'<a href="{_href(f, base)}">{escape(f.name)}</a>' for f in seq.files)
        out += f'<p class="meta">the edit: {links}</p>\n'
    return out


def _run_ids(seq: SequenceRun, sid: str) -> list[tuple[ShotRun, str, str, float]]:
    """Each nested run with its section's id, its title and the scene time of its frame 0."""
    starts = {t.entry: t.start for t in seq.transitions if t.start is not None}
    out = []
    for j, run in enumerate(seq.shots):
        title = f"{seq.name}: shot {run.folder.name}"
        out.append((run, f"{sid}-shot-{j + 1}-{_slug(run.folder.name)}", title, 0.0))
    for j, run in enumerate(seq.transition_runs):
        name = run.folder.name
        title = f"{seq.name}: transition into {name}"
        out.append((run, f"{sid}-transition-{j + 1}-{_slug(name)}", title, starts.get(name, 0.0)))
    return out


def _seq_meta(seq: SequenceRun, base: Path) -> str:
    meta = []
    if seq.source:
        meta.append(f"sequence file {escape(seq.source)}")
    label = Path(os.path.relpath(seq.folder, base)).as_posix() + "/"
    meta.append(f'folder <a href="{_href(seq.folder, base)}/">{escape(label)}</a>')
    meta.append(f"{_e(seq.fps)} fps")
    if seq.start_timecode:
        meta.append(f"starts at {escape(seq.start_timecode)}")
    cuts = ", ".join(f"{c:.2f}" for c in seq.cuts)
    meta.append(
        f"{len(seq.entries)} entries, " + (f"cuts at {escape(cuts)} s" if cuts else "no cut")
    )
    return f'<p class="meta">{_DOT.join(meta)}</p>\n'


def _shown_in(seq: SequenceRun, run: ShotRun) -> str:
    """Where the edit shows a nested run: its entries and intervals, else not at all."""
    shown = [
        f"{e.name} ({e.start:.2f}\u2013{e.end:.2f} s)" for e in seq.entries if e.run == run.folder
    ]
    return ("shown in " + ", ".join(shown)) if shown else "not shown in the edit"


def _seq_section(seq: SequenceRun, sid: str, base: Path, width: int) -> str:
    """The edit: timeline, checks, cut, continuity, scores, transitions, its runs."""
    runs = _run_ids(seq, sid)
    by_folder = {run.folder: f"#{rid}" for run, rid, _, _ in runs}
    by_shot = {run.folder.name: f"#{rid}" for run, rid, _, _ in runs if run in seq.shots}
    items = "".join(
        f'<li><a href="#{rid}">{escape(title)}</a> {_badge(run.verdict)}'
        f" {escape(_shown_in(seq, run))}</li>\n"
        for run, rid, title, _ in runs
    )
    parts = [
        f'<section class="sequence" id="{sid}" data-verdict="{seq.run.verdict}"'
        f' data-continuity="{"fail" if seq.failed else "pass"}">\n',
        '<nav class="shotnav"><a href="#index">\u2191 index</a></nav>\n',
        f"<h2>sequence {escape(seq.name)} {_badge(seq.run.verdict)}</h2>\n",
        _seq_meta(seq, base),
        "<h3>Timeline</h3>\n",
        _timeline(seq, by_folder, width),
        "<h3>Checks</h3>\n",
        _checks(seq.run, base),
        "<h3>Continuity</h3>\n",
        _continuity(seq),
        "<h3>Scores</h3>\n",
        _scores(seq, by_shot),
        "<h3>Transitions</h3>\n",
        _transitions(seq),
        "<h3>The cut</h3>\n",
        _edit_files(seq, base),
        "<h3>Runs</h3>\n",
        f'<ul class="runs">\n{items}</ul>\n' if items else '<p class="note">no runs</p>\n',
        "</section>\n",
    ]
    return "".join(parts)


def _seq_sections(
    seq: SequenceRun, sid: str, base: Path, look: tuple[int, int], progress: Progress
) -> str:
    """The sequence's section, then one ordinary section per nested run (``look``: the
    contact sheet's most frames and thumbnail width)."""
    thumbs, width = look
    if progress is not None:
        progress(seq.name)
    out = _seq_section(seq, sid, base, width)
    runs = _run_ids(seq, sid)
    for j, (run, rid, title, t0) in enumerate(runs):
        if progress is not None:
            progress(title)
        parts = [
            '<a href="#index">\u2191 index</a>',
            f'<a href="#{sid}">\u2191 sequence {escape(seq.name)}</a>',
        ]
        if j > 0:
            parts.append(
                f'<a href="#{runs[j - 1][1]}" rel="prev">\u2190 {escape(runs[j - 1][2])}</a>'
            )
        if j + 1 < len(runs):
            parts.append(
                f'<a href="#{runs[j + 1][1]}" rel="next">{escape(runs[j + 1][2])} \u2192</a>'
            )
        nav = '<nav class="shotnav">' + "".join(parts) + "</nav>\n"
        shown = replace(run, name=title)
        out += _section(shown, rid, nav, base, thumbs, width, t0=t0)
    return out


def _seq_index(seqs: list[SequenceRun], ids: list[str], base: Path) -> str:
    body = ""
    for seq, sid in zip(seqs, ids, strict=True):
        failed = seq.failed
        gated = sum(1 for v in failed if v.gated)
        label = Path(os.path.relpath(seq.folder, base)).as_posix() + "/"
        body += (
            f'<tr><td><a href="#{sid}">{escape(seq.name)}</a></td>'
            f"<td>{_badge(seq.run.verdict)}</td>"
            f'<td class="num">{len(seq.entries)}</td><td class="num">{len(seq.runs)}</td>'
            f'<td class="num">{len(failed)} of {len(seq.continuity)}</td>'
            f'<td class="num">{gated}</td><td>{escape(label)}</td></tr>\n'
        )
    head = ("sequence", "verdict", "entries", "runs", "continuity failed", "gated", "folder")
    return _table(head, body, "sequences")


# --------------------------------------------------------------------------- page


def _nav(ids: list[str], names: list[str], i: int) -> str:
    parts = ['<a href="#index">\u2191 index</a>']
    if i > 0:
        parts.append(f'<a href="#{ids[i - 1]}" rel="prev">\u2190 {escape(names[i - 1])}</a>')
    if i + 1 < len(ids):
        parts.append(f'<a href="#{ids[i + 1]}" rel="next">{escape(names[i + 1])} \u2192</a>')
    return '<nav class="shotnav">' + "".join(parts) + "</nav>\n"


def _section(
    run: ShotRun, sid: str, nav: str, base: Path, thumbs: int, width: int, t0: float = 0.0
) -> str:
    s = run.summary or {}
    meta = []
    source = s.get("source") or _get(run.check, "file")
    if source:
        meta.append(f"shot file {escape(str(source))}")
    meta.append(
        f'folder <a href="{_href(run.folder, base)}/">{escape(_folder_label(run, base))}</a>'
    )
    if s.get("shotkit_version"):
        meta.append(f"shotkit {escape(str(s['shotkit_version']))}")
    parts = [
        f'<section class="shot" id="{sid}" data-verdict="{run.verdict}">\n',
        nav,
        f"<h2>{escape(run.name)} {_badge(run.verdict)}</h2>\n",
        f'<p class="meta">{_DOT.join(meta)}</p>\n',
        "<h3>Checks</h3>\n",
        _checks(run, base),
        "<h3>Figures</h3>\n",
        _figures(run),
        _all_series(run),
        "<h3>Contact sheet</h3>\n",
        _sheet(run, base, thumbs, width, t0),
        _videos(run, base),
        "<h3>Plots</h3>\n",
        _plots(run, base),
        "</section>\n",
    ]
    return "".join(parts)


def _folder_label(run: ShotRun, base: Path) -> str:
    return Path(os.path.relpath(run.folder, base)).as_posix() + "/"


def _index(runs: list[ShotRun], ids: list[str], base: Path) -> str:
    body = ""
    for run, sid in zip(runs, ids, strict=True):
        s = run.summary or {}
        checks = _get(run.check, "checks")
        if isinstance(checks, list):
            bad = sum(1 for k in checks if isinstance(k, dict) and k.get("passed") is not True)
            counts = f"{bad} of {len(checks)}"
        else:
            counts = "\u2014"
        body += (
            f'<tr><td><a href="#{sid}">{escape(run.name)}</a></td><td>{_badge(run.verdict)}</td>'
            f'<td class="num">{escape(counts)}</td><td class="num">{_e(s.get("steps"))}</td>'
            + _converged_cells(s)
            + f'<td class="num">{_e(s.get("frames"))}</td>'
            f"<td>{escape(_folder_label(run, base))}</td></tr>\n"
        )
    head = (
        "shot",
        "verdict",
        "checks failed",
        "steps",
        "converged",
        "final error",
        "frames",
        "folder",
    )
    return '<nav id="index">\n' + _table(head, body, "index") + "</nav>\n"


def _suites(suites: list[Suite], base: Path) -> str:
    out = ""
    for suite in suites:
        verdict = "pass" if suite.passed else "fail"
        bad = sum(1 for s in suite.shots if s.get("passed") is not True)
        rel = Path(os.path.relpath(suite.folder, base)).as_posix()
        label = (suite.folder.name if rel == "." else rel) + "/"
        out += (
            f'<p class="suite">suite {escape(label)}: {_badge(verdict)}'
            f" {bad} of {len(suite.shots)} shots failed</p>\n"
        )
    return out


def _titles(runs: list[ShotRun], seqs: list[SequenceRun]) -> tuple[str, str]:
    """The page's title and its summary line."""
    failed = sum(1 for r in runs if r.verdict == "fail")
    checked = sum(1 for r in runs if r.verdict != "unchecked")
    shots = f"{len(runs)} shot{'s' if len(runs) != 1 else ''}"
    line = f"{len(runs)} shots, {checked} checked, {failed} failed"
    if not seqs:
        return f"shotkit report: {runs[0].name if len(runs) == 1 else shots}", line
    what = f"{len(seqs)} sequence{'s' if len(seqs) != 1 else ''}"
    bad = sum(len(q.failed) for q in seqs)
    seq_line = f"{what}, {bad} continuity verdicts failed"
    if runs:
        return f"shotkit report: {shots}, {what}", f"{line}; {seq_line}"
    if len(seqs) == 1:
        return f"shotkit report: sequence {seqs[0].name}", seq_line
    return f"shotkit report: {what}", seq_line


def render_page(
    runs: list[ShotRun],
    suites: list[Suite],
    base: Path,
    *,
    thumbs: int = 16,
    width: int = 320,
    progress: Progress = None,
    sequences: list[SequenceRun] | None = None,
) -> str:
    """The report's HTML.

    Parameters
    ----------
    runs : list of ShotRun
        The shots, in page order.
    suites : list of Suite
        The suites' verdicts shown at the top.
    base : Path
        The folder the page will be written in (links are relative to it).
    thumbs : int
        Most frames on a contact sheet.
    width : int
        Width of a contact-sheet thumbnail (pixels).
    progress : callable, optional
        Called with each shot's name as its section is built.
    sequences : list of SequenceRun, optional
        The sequences, in page order, after the shots: each a section (timeline,
        continuity, scores, transitions, the cut) followed by one per nested run.
        None or empty: the page of the shots alone, as before sequences.

    Returns
    -------
    str
        The page; the same inputs give the same text.
    """
    seqs = list(sequences or [])
    ids = [f"shot-{i + 1}-{_slug(r.name)}" for i, r in enumerate(runs)]
    seq_ids = [f"seq-{i + 1}-{_slug(q.name)}" for i, q in enumerate(seqs)]
    names = [r.name for r in runs]
    title, summary_line = _titles(runs, seqs)
    sections = []
    for i, run in enumerate(runs):
        if progress is not None:
            progress(run.name)
        sections.append(_section(run, ids[i], _nav(ids, names, i), base, thumbs, width))
    for seq, sid in zip(seqs, seq_ids, strict=True):
        sections.append(_seq_sections(seq, sid, base, (thumbs, width), progress))
    index = _index(runs, ids, base) if runs or not seqs else ""
    if seqs:
        index = '<nav id="index">\n' + index.removeprefix('<nav id="index">\n')
        index = index.removesuffix("</nav>\n") + _seq_index(seqs, seq_ids, base) + "</nav>\n"
    css = _CSS + (_SEQ_CSS if seqs else "")
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f'<meta name="generator" content="{GENERATOR}">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>{escape(title)}</title>\n<style>{css}</style>\n</head>\n<body>\n"
        f"<header>\n<h1>{escape(title)}</h1>\n"
        f'<p class="meta">{escape(summary_line)}</p>\n'
        + _suites(suites, base)
        + index
        + "</header>\n"
        + "".join(sections)
        + "</body>\n</html>\n"
    )
