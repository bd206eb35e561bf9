"""Every key of the shot file's JSON schema is documented in the README's reference."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]


def _keys(node: Any, out: set[str]) -> set[str]:
    if isinstance(node, dict):
        props = node.get("properties")
        if isinstance(props, dict):
            out.update(props)
        for v in node.values():
            _keys(v, out)
    elif isinstance(node, list):
        for v in node:
            _keys(v, out)
    return out


def test_every_schema_key_is_in_the_readme():
    """A key counts as documented when the README shows it as ``key:`` (YAML) or names
    it in backticks; the reference starts at "## Shot language reference"."""
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    reference = readme[readme.index("## Shot language reference") :]
    keys: set[str] = set()
    for name in ("shot", "scene"):
        _keys(json.loads((ROOT / "schemas" / f"{name}.schema.json").read_text()), keys)
    missing = sorted(
        k
        for k in keys
        if not re.search(rf"(?<![A-Za-z0-9_]){re.escape(k)}\s*:|`{re.escape(k)}`", reference)
    )
    assert not missing, f"schema keys missing from the README reference: {missing}"
    assert len(keys) > 150  # the walk found the schema's keys
