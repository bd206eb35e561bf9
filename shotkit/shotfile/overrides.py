"""``--set output.KEY=VALUE``: keys of a shot's ``output:`` given on the command line.

:func:`output_overrides` parses and validates the pairs once, before any shot is read
(each value against its key's own model, so a bad one is a one-line usage error naming
the flag); ``load_shot(..., output=...)`` then puts them over the file's ``output:``
before the shot is validated, so references and work limits are checked as for the
file's own keys. Every key of ``output:`` is settable, the registered sink settings
(``OUTPUTS``) included: a new sink's setting has its flag without a line of CLI code.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import yaml
from pydantic import ValidationError

from shotkit.errors import UsageError
from shotkit.shotfile.shot import output_model

__all__ = ["output_overrides", "with_output"]

_PREFIX = "output."


def _first_error(exc: ValidationError, key: str) -> str:
    """The first validation error of ``key``'s value, in words, with its sub-path."""
    err = exc.errors(include_url=False)[0]
    path = ".".join(str(p) for p in err["loc"][1:] if not str(p).startswith("function-"))
    return (f"{path}: " if path else "") + str(err["msg"])


def output_overrides(pairs: Sequence[str]) -> dict[str, Any]:
    """``["output.video=mp4", "output.size=[320, 240]"]`` -> ``{"video": "mp4", ...}``.

    A value is YAML (``mp4``, ``[320, 240]``, ``{formats: [gltf]}``, ``false``); a key
    given twice takes its last value.

    Raises
    ------
    UsageError
        A pair that is not ``output.KEY=VALUE``, a key ``output:`` does not have (with
        the keys it has), a value that is not YAML or not valid for its key.
    """
    model = output_model()
    out: dict[str, Any] = {}
    for pair in pairs:
        where = f"--set {pair}"
        name, eq, text = pair.partition("=")
        key = name.strip().removeprefix(_PREFIX)
        if not eq or not name.strip().startswith(_PREFIX) or not key:
            raise UsageError(f"{where}: expected output.KEY=VALUE such as output.video=mp4")
        if key not in model.model_fields:
            keys = ", ".join(model.model_fields)
            raise UsageError(f"{where}: output: has no key '{key}' (its keys: {keys})")
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            problem = str(getattr(exc, "problem", None) or "not YAML")
            raise UsageError(f"{where}: the value is not YAML: {problem}") from None
        try:
            model.model_validate({key: value})
        except ValidationError as exc:
            raise UsageError(f"{where}: {_first_error(exc, key)}") from None
        out[key] = value
    return out


def with_output(data: Any, output: Mapping[str, Any]) -> Any:
    """The shot document ``data`` with ``output`` over its ``output:`` keys (a copy; a
    document or an ``output:`` that is no mapping is left for validation to refuse)."""
    if not output or not isinstance(data, dict):
        return data
    own = data.get("output")
    if own is None:
        own = {}
    if not isinstance(own, dict):
        return data
    return {**data, "output": {**own, **output}}


#: The keys of a simulated shot that a ``camera_path`` replaces.
_SIMULATED = ("move", "task", "beats", "secondary")


def with_camera_path(data: Any, camera: str) -> Any:
    """The shot document ``data`` measuring the camera file ``camera`` (``measure
    --camera``; a path relative to the shot file, or absolute): its ``camera_path.file``
    replaced (its ``format``, ``node`` and ``prim`` dropped when the file's suffix
    differs), or, for a simulated shot, a ``camera_path`` in place of its task (``move``,
    ``task``, ``beats`` and ``secondary`` dropped). A copy; a document that is no mapping
    is left for validation to refuse."""
    if not isinstance(data, dict):
        return data
    own = data.get("camera_path")
    out = {k: v for k, v in data.items() if k not in _SIMULATED}
    if isinstance(own, dict):
        old = str(own.get("file", ""))
        same = old.rsplit(".", 1)[-1].lower() == camera.rsplit(".", 1)[-1].lower()
        keep = {k: v for k, v in own.items() if same or k == "time_offset"}
        out["camera_path"] = {**keep, "file": camera}
    else:
        out["camera_path"] = {"file": camera}
    return out
