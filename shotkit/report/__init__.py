"""HTML reports of shotkit output folders (``shotkit report``, also written by ``check``).

A report is one self-contained HTML page (plain HTML and CSS, no script): an index of
the shots with their verdicts, then one section per shot with its checks (from
``check.json``, when ``shotkit check`` wrote one), the figures of its ``summary.json``
with their thresholds, a contact sheet of its frames (thumbnails embedded in the page),
its video and its plots (linked relative to the page). The same folders give the same
bytes.
"""

from __future__ import annotations

from shotkit.report.collect import ShotRun, find_outputs, load_run
from shotkit.report.write import GENERATOR, build_report, is_report

__all__ = ["GENERATOR", "ShotRun", "build_report", "find_outputs", "is_report", "load_run"]
