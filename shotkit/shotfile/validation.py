"""Turn pydantic validation errors into located one-line reports.

Each error of a :class:`pydantic.ValidationError` becomes one line
``file:line:col: field.path: message``: the position comes from the
:class:`~shotkit.shotfile.yamlio.LoadedYaml` the data was read from, the field path is the
error's ``loc`` without the components that are not in the data (discriminated-union tags,
union member names), and the message is pydantic's, cleaned up for a shot author:

- ``Value error, `` / ``Assertion failed, `` prefixes removed, first letter lower case;
- the offending value appended, ``(got 'abc')``, for type and constraint errors;
- an unknown field: ``unknown field 'gian'; did you mean 'gain'?`` (the suggestion needs
  the model class, to know which fields are allowed there);
- an unknown union tag: ``unknown kind 'pont'; expected one of: point, line; did you mean
  'point'?``, located at the tag's value;
- a missing field: ``required field is missing``, located at the mapping that lacks it;
- an error about one member of a plain (not discriminated) union ends with
  ``(as Member)``, since pydantic reports one error per member tried.

With the model class, the positions of union tags in a ``loc`` are known from the types
(a tag such as ``points`` may also be a field name); without it, the data decides
(:meth:`~shotkit.shotfile.yamlio.LoadedYaml.walk`).

Lines are sorted by position; :func:`validate` raises them all at once as a
:class:`~shotkit.errors.SpecError`.
"""

from __future__ import annotations

import difflib
import re
import types
from collections.abc import Mapping, Sequence
from typing import Annotated, Any, Literal, TypeVar, Union, get_args, get_origin

from pydantic import BaseModel, RootModel, Tag, ValidationError

from shotkit.errors import SpecError
from shotkit.shotfile.yamlio import LoadedYaml, Loc, format_path

__all__ = ["format_validation_error", "validate"]

M = TypeVar("M", bound=BaseModel)

_PREFIXES = ("Value error, ", "Assertion failed, ")
#: Range errors: the key of their bound in ``ctx`` and the words before it.
_BOUND_WORDS = {
    "greater_than": ("gt", "greater than"),
    "greater_than_equal": ("ge", "greater than or equal to"),
    "less_than": ("lt", "less than"),
    "less_than_equal": ("le", "less than or equal to"),
}
#: Error types whose message already says all (no "(got ...)" appended).
_NO_GOT = frozenset(
    {
        "missing",
        "extra_forbidden",
        "union_tag_invalid",
        "union_tag_not_found",
        "value_error",
        "assertion_error",
    }
)
_MAPPING_TYPES = frozenset({"model_type", "model_attributes_type", "dict_type"})
_MEMBER_RE = re.compile(r"^function-(?:after|before|wrap|plain)\[.*,\s*([^,\]]+)\]$")


def validate(model_cls: type[M], loaded: LoadedYaml, *, context: Any = None) -> M:
    """Validate a loaded YAML document against a pydantic model, reporting every problem.

    Parameters
    ----------
    model_cls
        The pydantic model of the whole document.
    loaded
        The document, from :func:`shotkit.shotfile.yamlio.load_yaml`.
    context
        Passed to ``model_validate`` (for validators that need it).

    Returns
    -------
    model_cls
        The validated model instance.

    Raises
    ------
    SpecError
        With one located line per problem (:func:`format_validation_error`).
    """
    try:
        return model_cls.model_validate(loaded.data, context=context)
    except ValidationError as err:
        raise SpecError(format_validation_error(err, loaded, model_cls)) from None


def format_validation_error(
    err: ValidationError, loaded: LoadedYaml, model_cls: type[BaseModel] | None = None
) -> list[str]:
    """One ``file:line:col: field.path: message`` line per error, sorted by position.

    Parameters
    ----------
    err
        The error raised by validating ``loaded.data``.
    loaded
        The document the data came from (for positions).
    model_cls
        The model that was validated; when given, an unknown field gets a "did you mean"
        suggestion and a missing union tag lists the allowed ones.

    Returns
    -------
    list of str
        Distinct lines, sorted by (line, column); a top-level problem has no field path.
    """
    entries: list[tuple[tuple[int, int], int, str]] = []
    seen: set[str] = set()
    for index, e in enumerate(err.errors(include_url=False)):
        walked = _type_walk(model_cls, tuple(e["loc"])) if model_cls is not None else None
        tags = walked[1] if walked is not None else None
        loc, key, message, hint = _describe(e, loaded, model_cls, tags)
        dotted = format_path(loaded.field_path(loc, tags=tags))
        where = loaded.locate(loc, key=key, tags=tags)
        quiet = walked[2] if walked is not None else frozenset()
        text = f"{message}{_member_note(loaded, loc, tags, quiet)}{hint}"
        line = f"{loaded.where(loc, key=key, tags=tags)}: " + (
            f"{dotted}: {text}" if dotted else text
        )
        if line not in seen:
            seen.add(line)
            entries.append((where, index, line))
    entries.sort()
    return [line for _, _, line in entries]


# --------------------------------------------------------------------------- messages


def _describe(
    e: Mapping[str, Any],
    loaded: LoadedYaml,
    model_cls: type[BaseModel] | None,
    tags: frozenset[int] | None,
) -> tuple[Loc, bool, str, str]:
    """The loc to report at, whether to point at the key, the message and a hint."""
    typ: str = e["type"]
    loc: Loc = tuple(e["loc"])
    ctx: Mapping[str, Any] = e.get("ctx") or {}
    hint = ""
    if typ in ("union_tag_invalid", "union_tag_not_found"):
        disc = str(ctx.get("discriminator", "kind")).strip("'\"")
        if typ == "union_tag_invalid":
            kinds = re.findall(r"'((?:[^'\\]|\\.)*)'", str(ctx.get("expected_tags", "")))
            tag = str(ctx.get("tag", ""))
            message = f"unknown {disc} '{tag}'"
            if kinds:
                message += f"; expected one of: {', '.join(kinds)}"
                close = difflib.get_close_matches(tag, kinds, n=1, cutoff=0.6)
                if close:
                    hint = f"; did you mean '{close[0]}'?"
        else:
            kinds = _union_tags(model_cls, loc, disc) if model_cls is not None else []
            message = "required field is missing"
            if kinds:
                message += f"; expected one of: {', '.join(kinds)}"
            given = e.get("input")
            if isinstance(given, Mapping):
                keys = [str(k) for k in given]
                close = difflib.get_close_matches(disc, keys, n=1, cutoff=0.6)
                if close:
                    hint = f"; is '{close[0]}' a typo for '{disc}'?"
        return (*loc, disc), False, message, hint
    if typ == "extra_forbidden":
        name = str(loc[-1]) if loc else ""
        if model_cls is not None and loc:
            suggestion = _suggest(model_cls, loaded, loc, tags)
            if suggestion:
                hint = f"; did you mean '{suggestion}'?"
        return loc, True, f"unknown field '{name}'", hint
    if typ == "missing":
        last = loc[-1] if loc else None
        is_index = isinstance(last, int) and not isinstance(last, bool)
        return loc, False, "missing item" if is_index else "required field is missing", ""
    message = str(e.get("msg", ""))
    for prefix in _PREFIXES:
        if message.startswith(prefix):
            message = message[len(prefix) :]
    if typ in _MAPPING_TYPES:
        message = "expected a mapping"
    if typ in _BOUND_WORDS and isinstance(e.get("ctx"), dict):
        key, words = _BOUND_WORDS[typ]
        bound = e["ctx"].get(key)
        shown = message.rsplit(" ", 1)[-1]
        if isinstance(bound, float) and len(shown) > len(f"{bound:g}") + 4:
            message = f"Input should be {words} {bound:g}"  # not 0.000000000001
    if len(message) > 1 and message[0].isupper() and message[1].islower():
        message = message[0].lower() + message[1:]
    if "[key]" in loc:
        message = f"invalid key: {message}"
    if typ not in _NO_GOT and "input" in e:
        got = _show(e["input"])
        inp = e["input"]
        if typ == "string_type" and isinstance(inp, bool):
            got += "; YAML reads unquoted yes/no/on/off/true/false as booleans: quote it"
        elif typ == "string_type" and isinstance(inp, int | float):
            got += "; quote it to make it text"
        message += f" (got {got})"
    return loc, False, message, ""


def _show(value: Any) -> str:
    """A short YAML-flavoured rendering of an input value."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, str):
        text = value if len(value) <= 40 else value[:37] + "..."
        return "'" + text.replace("\n", "\\n") + "'"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, Sequence):
        return "a list"
    return type(value).__name__


def _member_note(
    loaded: LoadedYaml, loc: Loc, tags: frozenset[int] | None, quiet: frozenset[int] = frozenset()
) -> str:
    """``' (as PoseSpec)'`` when the error is about one member of a plain union.

    ``quiet``: positions of tags of callable-discriminated unions, which the value's own
    form already decides (saying "as inline" would add nothing).
    """
    walk = loaded.walk(loc, tags=tags)
    names: list[str] = []
    for i, comp, node in walk.skipped:
        if comp == "[key]" or (tags is not None and i not in tags) or i in quiet:
            continue
        if tags is None and i == len(loc) - 1 and isinstance(node, dict | list):
            continue  # the missing field itself
        if isinstance(node, dict) and comp in node.values():
            continue  # a discriminated-union tag: the data already says it
        m = _MEMBER_RE.match(str(comp))
        names.append(re.sub(r"^constrained-", "", m.group(1).strip() if m else str(comp)))
    return f" (as {' / '.join(names)})" if names else ""


# --------------------------------------------------------------------------- model walk


def _is_model(tp: Any) -> bool:
    # ``list[int]`` passes ``isinstance(tp, type)`` on Python 3.10, and pydantic < 2.11's
    # ``issubclass`` (ABCMeta's) raises TypeError for it: rule out parametrized generics.
    return isinstance(tp, type) and get_origin(tp) is None and issubclass(tp, BaseModel)


def _expand(tp: Any) -> list[Any]:
    """The members of a type: through Annotated, unions and RootModel."""
    out: list[Any] = []
    todo = [tp]
    while todo:
        t = todo.pop(0)
        origin = get_origin(t)
        if origin is Annotated:
            todo.insert(0, get_args(t)[0])
        elif origin is Union or origin is types.UnionType:
            todo[0:0] = list(get_args(t))
        elif _is_model(t) and issubclass(t, RootModel) and "root" in t.model_fields:
            todo.insert(0, t.model_fields["root"].annotation)
        else:
            out.append(t)
    return out


def _field_names(model: type[BaseModel]) -> dict[str, Any]:
    """Every name a field accepts (name and string aliases) -> its annotation."""
    names: dict[str, Any] = {}
    for name, info in model.model_fields.items():
        names[name] = info.annotation
        for alias in (info.alias, info.validation_alias):
            if isinstance(alias, str):
                names[alias] = info.annotation
    return names


def _step(tp: Any, comp: str | int) -> list[Any] | None:
    """The type(s) one loc component below ``tp``, or None if it does not apply."""
    if _is_model(tp):
        if isinstance(comp, str):
            fields = _field_names(tp)
            if comp in fields:
                return [fields[comp]]
        return None
    origin, args = get_origin(tp), get_args(tp)
    if isinstance(comp, int) and origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return [args[0]]
        return [args[comp]] if 0 <= comp < len(args) else None
    if isinstance(comp, int) and isinstance(origin, type) and issubclass(origin, Sequence | set):
        return [args[0]] if args else None
    if isinstance(comp, str) and isinstance(origin, type) and issubclass(origin, Mapping):
        return [args[1]] if len(args) == 2 else None
    return None


def _tagged_members(tp: Any) -> dict[Any, Any]:
    """Members of a callable-discriminated union by their ``Tag``: tag -> type."""
    out: dict[Any, Any] = {}
    todo = [tp]
    while todo:
        t = todo.pop(0)
        origin = get_origin(t)
        if origin is Annotated:
            inner, *meta = get_args(t)
            for m in meta:
                if isinstance(m, Tag):
                    out[m.tag] = inner
            todo.insert(0, inner)
        elif origin is Union or origin is types.UnionType:
            todo[0:0] = list(get_args(t))
    return out


def _has_tag(model: type[BaseModel], tag: Any) -> bool:
    for ann in _field_names(model).values():
        for t in _expand(ann):
            if get_origin(t) is Literal and tag in get_args(t):
                return True
    return False


def _type_walk(
    model_cls: type[BaseModel], loc: Loc
) -> tuple[list[type[BaseModel]], frozenset[int], frozenset[int]]:
    """Follow ``loc`` through the model's types.

    Returns
    -------
    models : list of type
        The model classes that may sit at ``loc`` (narrowed by the union tags in it).
    tags : frozenset of int
        The positions in ``loc`` that name a union member (a discriminated-union tag, a
        model or type name): pydantic inserts one wherever a union has several members.
    quiet : frozenset of int
        Those of ``tags`` that are ``Tag`` values of a callable-discriminated union.
    """
    quiet: set[int] = set()
    cands: list[Any] = [model_cls]
    tags: set[int] = set()
    for i, comp in enumerate(loc):
        leaves = [leaf for c in cands for leaf in _expand(c) if leaf is not type(None)]
        if len(leaves) > 1:
            tags.add(i)
            tagged = {k: v for c in cands for k, v in _tagged_members(c).items()}
            if comp in tagged:
                cands = [tagged[comp]]
                quiet.add(i)
                continue
            m = _MEMBER_RE.match(str(comp))
            name = m.group(1).strip() if m else comp
            chosen = [
                leaf
                for leaf in leaves
                if _is_model(leaf) and (leaf.__name__ == name or _has_tag(leaf, comp))
            ]
            cands = chosen or leaves
            continue
        cands = [r for leaf in leaves for r in (_step(leaf, comp) or [])]
        if not cands:
            break  # beyond what the types tell (an unknown field, a custom type)
    models = [leaf for c in cands for leaf in _expand(c) if _is_model(leaf)]
    return models, frozenset(tags), frozenset(quiet)


def _models_at(model_cls: type[BaseModel], loc: Loc) -> list[type[BaseModel]]:
    """The model classes that may sit at ``loc``."""
    return _type_walk(model_cls, loc)[0]  # models only


def _suggest(
    model_cls: type[BaseModel], loaded: LoadedYaml, loc: Loc, tags: frozenset[int] | None
) -> str | None:
    """The closest allowed field name to the unknown key ``loc[-1]``, if any is close."""
    allowed: set[str] = set()
    for model in _models_at(model_cls, loc[:-1]):
        allowed.update(_field_names(model))
    node: Any = loaded.data
    for comp in loaded.walk(loc, tags=tags).path[:-1]:
        node = node[comp]
    present = set(node) if isinstance(node, dict) else set()
    options = sorted(allowed - present)
    close = difflib.get_close_matches(str(loc[-1]), options, n=1, cutoff=0.6)
    return close[0] if close else None


def _union_tags(model_cls: type[BaseModel], loc: Loc, disc: str) -> list[str]:
    """The allowed values of the discriminator ``disc`` of the union at ``loc``."""
    tags: list[str] = []
    for model in _models_at(model_cls, loc):
        ann = _field_names(model).get(disc)
        for t in _expand(ann) if ann is not None else []:
            if get_origin(t) is Literal:
                tags.extend(str(v) for v in get_args(t) if str(v) not in tags)
    return tags
