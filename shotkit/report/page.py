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
from html import escape
from pathlib import Path
from typing import Any
from urllib.parse import quote

from shotkit.report.collect import ShotRun, Suite, is_image
from shotkit.report.thumbs import contact_indices, thumbnail

__all__ = ["GENERATOR", "render_page"]

#: The generator ``<meta>`` of every report: a file that has it may be overwritten.
GENERATOR = "shotkit report"

_UNDER = ' class="under"'
_DOT = " \u00b7 "
_WORDS = {"pass": "PASS", "fail": "FAIL", "unchecked": "NOT CHECKED"}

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


def _run_rows(rows: _Rows, s: dict[str, Any]) -> None:
    """The loop's figures: steps, time, convergence, errors, rank, conditioning, frames."""
    rows.add("steps", s.get("steps"))
    rows.add("simulated time (s)", s.get("simulated_time"))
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


def _sheet(run: ShotRun, base: Path, n: int, width: int) -> str:
    if not run.frames:
        return '<p class="note">no frames (rendered with --no-frames, or none in the shot)</p>\n'
    fps = _get(run.summary, "fps")
    figs = []
    for i in contact_indices(len(run.frames), n):
        path = run.frames[i]
        number = path.stem.rsplit("_", 1)[-1]
        label = f"frame {int(number)}" if number.isdigit() else path.stem
        if isinstance(fps, (int, float)) and fps > 0 and number.isdigit():
            label += f" \u00b7 {int(number) / fps:.2f} s"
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


# --------------------------------------------------------------------------- page


def _nav(ids: list[str], names: list[str], i: int) -> str:
    parts = ['<a href="#index">\u2191 index</a>']
    if i > 0:
        parts.append(f'<a href="#{ids[i - 1]}" rel="prev">\u2190 {escape(names[i - 1])}</a>')
    if i + 1 < len(ids):
        parts.append(f'<a href="#{ids[i + 1]}" rel="next">{escape(names[i + 1])} \u2192</a>')
    return '<nav class="shotnav">' + "".join(parts) + "</nav>\n"


def _section(run: ShotRun, sid: str, nav: str, base: Path, thumbs: int, width: int) -> str:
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
        _sheet(run, base, thumbs, width),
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
            f'<td>{_e(s.get("converged"))}</td><td class="num">{_e(s.get("final_error"))}</td>'
            f'<td class="num">{_e(s.get("frames"))}</td>'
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


def render_page(
    runs: list[ShotRun],
    suites: list[Suite],
    base: Path,
    *,
    thumbs: int = 16,
    width: int = 320,
    progress: Callable[[str], None] | None = None,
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

    Returns
    -------
    str
        The page; the same inputs give the same text.
    """
    ids = [f"shot-{i + 1}-{_slug(r.name)}" for i, r in enumerate(runs)]
    names = [r.name for r in runs]
    failed = sum(1 for r in runs if r.verdict == "fail")
    checked = sum(1 for r in runs if r.verdict != "unchecked")
    title = f"shotkit report: {len(runs)} shot{'s' if len(runs) != 1 else ''}"
    if len(runs) == 1:
        title = f"shotkit report: {runs[0].name}"
    sections = []
    for i, run in enumerate(runs):
        if progress is not None:
            progress(run.name)
        sections.append(_section(run, ids[i], _nav(ids, names, i), base, thumbs, width))
    summary_line = f"{len(runs)} shots, {checked} checked, {failed} failed"
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f'<meta name="generator" content="{GENERATOR}">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>{escape(title)}</title>\n<style>{_CSS}</style>\n</head>\n<body>\n"
        f"<header>\n<h1>{escape(title)}</h1>\n"
        f'<p class="meta">{escape(summary_line)}</p>\n'
        + _suites(suites, base)
        + _index(runs, ids, base)
        + "</header>\n"
        + "".join(sections)
        + "</body>\n</html>\n"
    )
