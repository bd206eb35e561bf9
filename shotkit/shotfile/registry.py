"""The kinds of entry a shot file's lists take, by ``kind``: one registry per list.

A shot's ``task`` (features), ``secondary`` (costs and constraints) and ``move`` (named
camera moves) are discriminated unions on ``kind``. Each registry below holds the file
models of one of them; :func:`shotkit.shotfile.shot.shot_model` builds the shot model
from them, so a kind registered here is validated, located, listed in "expected one
of" messages and written into the JSON Schema like the built-in ones.

A model names the function that builds its run-time object in ``builder``: a
``"module:function"`` path (imported when a shot is compiled, so this layer imports
nothing above it) or the function itself. The compiler calls it with the validated
entry (ARCHITECTURE.md, "Kinds and their registries", gives the signatures). Adding a
kind is then one module: its model (a subclass of :class:`FeatureEntry`, :class:`SecondaryEntry` or
:class:`MoveEntryBase` with ``kind: Literal[...]``) registered with ``add``, and its
builder. See ARCHITECTURE.md for where the built-in kinds live.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterable, Iterator
from typing import TYPE_CHECKING, Annotated, Any, ClassVar, Generic, TypeVar, Union, get_args

from pydantic import Field

from shotkit.shotfile.common import Name, Positive, Strict

__all__ = [
    "Entry",
    "FeatureEntry",
    "Kinds",
    "MoveEntryBase",
    "SecondaryEntry",
    "kinds_of",
    "resolve",
]

Loc = tuple[str | int, ...]


class Entry(Strict):
    """An entry of a kind-discriminated list (subclasses declare ``kind: Literal[...]``)."""

    if TYPE_CHECKING:
        kind: str

    #: What builds the run-time object: ``"package.module:function"`` or a callable.
    builder: ClassVar[str | Callable[..., Any] | None] = None

    def check(self, objects: dict[str, Any]) -> list[tuple[Loc, str]]:
        """Problems only this kind knows of, given the scene's objects by name.

        ``objects`` maps names to :class:`~shotkit.shotfile.scene.ObjectSpec`; every
        reference is already known to exist. Returns ``(location in the entry, message)``
        pairs; the default has none.
        """
        return []


class SecondaryEntry(Entry):
    """Fields every ``secondary`` entry has."""

    name: Name | None = Field(None, description="label in outputs (default: the kind)")
    weight: Positive = Field(1.0, description="gain of the secondary motion (1/s)")

    #: True for kinds that are hard constraints only the ``qp`` solver can keep (rigs).
    needs_qp: ClassVar[bool] = False


class FeatureEntry(Entry):
    """Base of ``task`` entries; their shared fields are in ``shotfile.features``."""


class MoveEntryBase(Entry):
    """Base of named camera moves: each expands into ordinary shot entries."""

    def expand(self) -> tuple[list[dict[str, Any]], dict[str, Any], list[dict[str, Any]]]:
        """(task entries, control settings, secondary entries), as shot-file dictionaries."""
        raise NotImplementedError


E = TypeVar("E", bound=Entry)


def kinds_of(model: type[Entry]) -> tuple[str, ...]:
    """The ``kind`` literals of an entry model (usually one)."""
    field = model.model_fields.get("kind")
    values = get_args(field.annotation) if field is not None else ()
    if not values or not all(isinstance(v, str) for v in values):
        raise TypeError(f"{model.__name__} needs a field kind: Literal['<name>', ...]")
    return tuple(values)


class Kinds(Generic[E]):
    """The registered models of one list of a shot file, in registration order.

    Parameters
    ----------
    what : str
        What an entry is, for messages ("feature", "secondary cost", "camera move").
    base : type
        The class every model of this list derives from.
    models : iterable of type
        The built-in models, registered in this order (the order of the schema's union).
    """

    def __init__(self, what: str, base: type[E], models: Iterable[type[E]] = ()) -> None:
        self.what = what
        self.base = base
        self._models: dict[str, type[E]] = {}
        self.version = 0  # bumped on every change: shot_model() rebuilds on it
        for model in models:
            self.add(model)

    def add(self, model: type[E]) -> type[E]:
        """Register ``model`` under its ``kind`` (usable as a class decorator)."""
        if not issubclass(model, self.base):
            raise TypeError(f"a {self.what} model derives from {self.base.__name__}")
        kinds = kinds_of(model)
        for kind in kinds:
            if kind in self._models and self._models[kind] is not model:
                raise ValueError(f"{self.what} kind '{kind}' is already registered")
        for kind in kinds:
            self._models[kind] = model
        self.version += 1
        return model

    def remove(self, model: type[E]) -> None:
        """Forget a model's kinds (for tests and plug-ins that register temporarily)."""
        for kind in kinds_of(model):
            if self._models.get(kind) is model:
                del self._models[kind]
        self.version += 1

    def __contains__(self, kind: object) -> bool:
        return kind in self._models

    def __iter__(self) -> Iterator[type[E]]:
        return iter(tuple(dict.fromkeys(self._models.values())))

    def union(self) -> Any:
        """The discriminated union of the registered models (a type annotation)."""
        models = tuple(self)
        member: Any = models[0] if len(models) == 1 else Union[models]  # noqa: UP007
        return Annotated[member, Field(discriminator="kind")]


def resolve(model: type[Entry]) -> Callable[..., Any]:
    """The builder function a model names (imported on first use)."""
    target = model.builder
    if target is None:
        raise LookupError(f"{model.__name__} names no builder")
    if callable(target):
        return target
    module, _, func = target.partition(":")
    return getattr(importlib.import_module(module), func)  # type: ignore[no-any-return,unused-ignore]
