"""Control profiles: the defaults of the ``control`` keys, resolved in the load phase.

Precedence, lowest first: the profile, then the shot's move, then the shot's own keys
(an explicit ``null`` is explicit too). See ``docs/`` for what each profile is for.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from shotkit.shotfile.shot import QP_ONLY, ControlSpec


class ProfileConflict(ValueError):
    """Control keys a shot writes that the solver its profile or move sets cannot honour.

    Attributes
    ----------
    keys : tuple of str
        The shot's keys only the ``qp`` solver honours.
    solver : str
        The solver set.
    source : str
        Who set it: ``profile <name>`` or ``move <kind>``.
    """

    def __init__(self, keys: tuple[str, ...], solver: str, source: str) -> None:
        self.keys, self.solver, self.source = keys, solver, source
        super().__init__(f"{', '.join(keys)}: {self.message(keys[0])}")

    def message(self, key: str) -> str:
        """The one-line problem of ``key``."""
        return (
            f"{key} needs solver: qp, and {self.source} sets solver: {self.solver}"
            f" (write solver: qp, or leave {key} out)"
        )


#: The control keys each profile sets (file units: m, s, degrees).
PROFILES: dict[str, dict[str, Any]] = {
    # the camera a director expects from a shot written with the defaults
    "cinematic": {
        "solver": "qp",
        "max_linear_accel": 3.0,
        "max_angular_accel": 180.0,
        "max_linear_jerk": 20.0,
        "max_angular_jerk": 1500.0,
        "smooth_start": 3.0,
        "feedforward": 1.0,
        "horizon": "level",
        "distance_band": 0.1,
        "plan": "auto",
    },
    # Marchand & Courty's law as the paper runs it (and ViSP's iteration counts)
    "paper": {
        "solver": "projection",
    },
}


def resolve_control(
    spec: ControlSpec, move: dict[str, Any] | None = None, move_kind: str | None = None
) -> tuple[ControlSpec, tuple[tuple[str, str], ...]]:
    """The control keys with their profile and move defaults filled in.

    Parameters
    ----------
    spec : ControlSpec
        The shot's ``control`` as validated from the file (``model_fields_set`` says
        which keys the file wrote).
    move : dict or None
        The control keys the shot's move sets (``Move.expand``), file units.
    move_kind : str or None
        The move's ``kind``, for the sources.

    Returns
    -------
    ControlSpec
        Every key resolved.
    sources : tuple of (key, source)
        Where each key's value comes from: ``"shot"``, ``"move <kind>"``,
        ``"profile <name>"`` or ``"default"``, in the model's field order.

    Raises
    ------
    ProfileConflict
        The shot writes a key only the ``qp`` solver can honour while its profile or
        move sets another solver (``profile: paper`` with ``horizon: level``).

    Notes
    -----
    Under ``solver: projection`` the keys only the ``qp`` solver can honour are dropped
    when they came from the profile or the move (one the shot writes is an error:
    :class:`ProfileConflict`, or :class:`ControlSpec`'s when the shot writes the solver
    too).
    """
    own = spec.model_dump(include=spec.model_fields_set)
    name = own.get("profile", "cinematic")
    profile = PROFILES[name]
    moved = dict(move or {})
    merged = {**profile, **moved, **own}
    sources: dict[str, str] = {}
    for key in ControlSpec.model_fields:
        if key in own:
            sources[key] = "shot"
        elif key in moved:
            sources[key] = f"move {move_kind}" if move_kind else "move"
        elif key in profile:
            sources[key] = f"profile {name}"
        else:
            sources[key] = "default"
    if merged.get("solver", "qp") != "qp":
        for key in QP_ONLY:
            if key in merged and sources[key] != "shot":
                merged.pop(key)
                sources[key] = "default"
        asked = [k for k in QP_ONLY if sources[k] == "shot" and merged[k] not in (None, "free")]
        if asked:
            raise ProfileConflict(tuple(asked), str(merged["solver"]), sources["solver"])
    merged["profile"] = name
    resolved = ControlSpec.model_validate(merged)
    return resolved, tuple(sources.items())


#: File units of the control keys (``shotkit compile`` prints them).
UNITS: dict[str, str] = {
    "gain": "1/s",
    "max_linear": "m/s",
    "max_angular": "deg/s",
    "smooth_start": "1/s",
    "max_linear_accel": "m/s^2",
    "max_angular_accel": "deg/s^2",
    "max_linear_jerk": "m/s^3",
    "max_angular_jerk": "deg/s^3",
    "horizon": "deg",
    "distance_band": "share",
}


class ControlKey(NamedTuple):
    """One resolved control key, as ``shotkit compile`` shows it.

    Attributes
    ----------
    key : str
    value : object
        JSON-ready, in file units (``None`` when off).
    unit : str
        File unit ("" for a choice or a dimensionless number).
    source : str
        ``"shot"``, ``"move <kind>"``, ``"profile <name>"`` or ``"default"``.
    """

    key: str
    value: Any
    unit: str
    source: str


def control_keys(spec: ControlSpec, sources: tuple[tuple[str, str], ...]) -> tuple[ControlKey, ...]:
    """The resolved control keys with their units and sources, in the model's order."""
    where = dict(sources)
    values = spec.model_dump(mode="json")
    unit = dict(UNITS)
    if isinstance(spec.horizon, str):
        unit["horizon"] = ""
    return tuple(
        ControlKey(key, values[key], unit.get(key, ""), where.get(key, "default"))
        for key in ControlSpec.model_fields
    )
