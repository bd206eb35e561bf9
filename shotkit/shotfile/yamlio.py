"""Model-independent YAML loading that remembers where every value came from.

:func:`load_yaml` reads a file into plain Python data (``dict``, ``list``, ``str``,
``int``, ``float``, ``bool``, ``None``) and keeps the 1-based line and column of every
key and value, so that later phases (pydantic validation, cross-reference checks) can
report ``file:line:col: field.path: message``. Every problem with the file itself
(missing, not UTF-8, empty, bad YAML syntax, forbidden tags, duplicate keys, alias bombs)
is raised as :class:`shotkit.errors.SpecError` in that same one-line form.

How the YAML is read
--------------------
The file is *composed* (``yaml.compose`` machinery with :class:`yaml.SafeLoader`), never
*constructed*: plain data is built here from the node graph. So no tag can create a Python
object; any tag other than the standard ``!!str``, ``!!int``, ``!!float``, ``!!bool``,
``!!null``, ``!!map`` and ``!!seq`` (e.g. ``!!python/object``, ``!!set``, ``!Local``) is an
error at the tag.

- Plain scalars are resolved by PyYAML's YAML 1.1 implicit resolvers. Known surprises:
  unquoted ``yes``/``no``/``on``/``off`` (any case variant PyYAML knows) are booleans;
  ``010`` is the octal 8; ``1:30`` is the sexagesimal 90; ``1e3`` (no dot, or no sign in
  the exponent) is the *string* ``'1e3'`` while ``1.0e+3`` is a float; ``.inf``/``.nan``
  are floats; ``~``, ``null`` and an empty value are ``None``. Dates such as
  ``2024-01-01`` stay strings. Quote a value to make it a string.
- Mapping keys are always strings: the key's text as written (``on: 1`` gives the key
  ``'on'``, ``1: a`` the key ``'1'``). A key must be a scalar, and may appear once.
- Merge keys (``<<: *base``, or ``<<: [*a, *b]``) are supported: explicit keys win over
  merged ones, and earlier merge sources over later ones.
- Anchors and aliases are expanded, but at most ``max_alias_nodes`` nodes may be built
  through aliases (a "billion laughs" file is refused at once); a recursive alias is an
  error.
- Only a single document is allowed, and its top level must be a mapping.

Locations of aliased data: the aliased value itself is located at the alias (``*name``),
everything inside it at the anchored definition, where the text actually is.
"""

from __future__ import annotations

import json
import re
import stat
from collections.abc import Collection, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from yaml.composer import Composer, ComposerError
from yaml.constructor import SafeConstructor
from yaml.events import AliasEvent
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode
from yaml.parser import Parser
from yaml.reader import Reader
from yaml.resolver import Resolver
from yaml.scanner import Scanner

from shotkit.errors import SpecError

__all__ = [
    "DEFAULT_MAX_ALIAS_NODES",
    "LoadedYaml",
    "Loc",
    "Walk",
    "format_path",
    "load_yaml",
    "parse_yaml",
]

#: A location in the data: mapping keys and list indices (pydantic's ``loc`` has this shape,
#: possibly with extra components such as union tags, which are skipped when walking).
Loc = tuple[str | int, ...]

#: How many nodes may be built through aliases before a file is refused.
DEFAULT_MAX_ALIAS_NODES = 10_000

_STD = "tag:yaml.org,2002:"
_STR, _INT, _FLOAT, _BOOL, _NULL = (_STD + t for t in ("str", "int", "float", "bool", "null"))
_MAP, _SEQ, _MERGE = _STD + "map", _STD + "seq", _STD + "merge"
#: Scalar tags kept as the scalar's text (a date stays a string; ``=`` is PyYAML's 'value').
_TEXT_TAGS = frozenset({_STR, _STD + "timestamp", _STD + "value"})
_SCALAR_TAGS = _TEXT_TAGS | {_INT, _FLOAT, _BOOL, _NULL}
_PLAIN_DATA = "only plain data is allowed (mappings, lists, strings, numbers, booleans, null)"
_KEY_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_\-]*$")


def format_path(path: Iterable[str | int]) -> str:
    """Render a data path the way a user reads it: ``tasks[0].desired.x``.

    Parameters
    ----------
    path
        Mapping keys (strings) and list indices (ints).

    Returns
    -------
    str
        Keys joined with dots, indices in brackets; a key that is not a plain identifier
        is shown quoted in brackets (``objects["my box"]``). Empty for the top level.
    """
    out = ""
    for part in path:
        if isinstance(part, int) and not isinstance(part, bool):
            out += f"[{part}]"
        elif _KEY_RE.match(str(part)):
            out += f".{part}" if out else str(part)
        else:
            out += f"[{json.dumps(str(part), ensure_ascii=False)}]"
    return out


@dataclass(frozen=True)
class Walk:
    """The result of following a loc through the data (see :meth:`LoadedYaml.walk`).

    Attributes
    ----------
    path : tuple
        The components of the loc found in the data, in order (a data path).
    skipped : tuple of (int, str or int, object)
        The other components: position in the loc, the component, and the data it was
        skipped at.
    key : bool
        The loc asks for the key of the last path component (pydantic's ``'[key]'``).
    """

    path: Loc
    skipped: tuple[tuple[int, str | int, Any], ...]
    key: bool


def _is_index(comp: Any) -> bool:
    return isinstance(comp, int) and not isinstance(comp, bool)


def _tag_like(comp: Any, node: Any) -> bool:
    """``comp`` is the value of a string field of the mapping ``node`` (a union tag)."""
    return (
        isinstance(node, dict)
        and isinstance(comp, str)
        and any(v == comp for v in node.values() if isinstance(v, str))
    )


def _missing_last(i: int, comp: Any, node: Any, n: int) -> bool:
    """The last component is absent where it could be: a missing field or list item."""
    return i == n - 1 and (
        (isinstance(node, dict) and isinstance(comp, str) and comp != "[key]")
        or (isinstance(node, list) and _is_index(comp))
    )


@dataclass(frozen=True)
class LoadedYaml:
    """A parsed YAML file: plain data plus the position of every key and value.

    Attributes
    ----------
    path : Path
        The file, as the user gave it (relative stays relative); used in messages.
    data : dict
        The document as plain Python data (the top level is always a mapping).
    """

    path: Path
    data: Any
    _values: dict[Loc, tuple[int, int]] = field(default_factory=dict, repr=False, compare=False)
    _keys: dict[Loc, tuple[int, int]] = field(default_factory=dict, repr=False, compare=False)
    #: False for data that was never text (``from_data``): messages name key paths only.
    positions: bool = True

    @classmethod
    def from_data(cls, data: Any, name: str = "<dict>") -> LoadedYaml:
        """Plain Python data (a dict of lists, strings, numbers...) as a document.

        Messages about it read ``<name>: field.path: message``: there are no lines.

        Raises
        ------
        SpecError
            The top level is not a mapping, a key is not text, or a value is not plain
            data (dict, list, tuple, str, int, float, bool, None).
        """
        problems: list[str] = []

        def plain(value: Any, path: Loc) -> Any:
            where = f"{name}: {format_path(path)}: " if path else f"{name}: "
            if isinstance(value, dict):
                out = {}
                for k, v in value.items():
                    if not isinstance(k, str):
                        problems.append(f"{where}keys must be text (got {k!r})")
                        continue
                    out[k] = plain(v, (*path, k))
                return out
            if isinstance(value, list | tuple):
                return [plain(v, (*path, i)) for i, v in enumerate(value)]
            if value is None or isinstance(value, str | bool | int | float):
                return value
            problems.append(f"{where}not plain data (got a {type(value).__name__})")
            return None

        if not isinstance(data, dict):
            raise SpecError(f"{name}: the top level must be a mapping")
        copied = plain(data, ())
        if problems:
            raise SpecError(problems)
        return cls(Path(name), copied, positions=False)

    def walk(self, loc: Iterable[str | int], *, tags: Collection[int] | None = None) -> Walk:
        """Follow ``loc`` through the data as far as it goes.

        Parameters
        ----------
        loc
            Keys and indices, e.g. a pydantic error's ``loc``. A component that is not a
            key (or index) of the data reached so far -- a discriminated-union tag such as
            ``'point'``, a union member name such as ``'PoseSpec'`` or
            ``'function-after[...]'``, or a missing field -- is skipped. The pydantic
            component ``'[key]'`` after a key selects that key rather than its value.
        tags
            Positions in ``loc`` known to be union tags or member names (from the model,
            see :mod:`shotkit.shotfile.validation`): always skipped. Without it, a component that
            is both a key of the mapping and the value of one of its string fields (the
            tag ``points`` of ``{kind: points, points: [...]}``) is taken as a tag if the
            rest of the loc then fits the data, and as a key otherwise.

        Returns
        -------
        Walk
        """
        loc = tuple(loc)
        return self._walk(self.data, loc, 0, (), (), False, tags)

    def _walk(
        self,
        node: Any,
        loc: Loc,
        i: int,
        path: Loc,
        skipped: tuple[tuple[int, str | int, Any], ...],
        key: bool,
        tags: Collection[int] | None,
    ) -> Walk:
        n = len(loc)
        while i < n:
            comp = loc[i]
            if tags is not None and i in tags:
                skipped += ((i, comp, node),)
            elif comp == "[key]" and path and isinstance(path[-1], str):
                key = True
            elif isinstance(node, dict) and isinstance(comp, str) and comp in node:
                if tags is None and i < n - 1 and _tag_like(comp, node):
                    alt = self._walk(node, loc, i + 1, path, (*skipped, (i, comp, node)), key, tags)
                    if all(
                        _tag_like(c, nd) or _missing_last(j, c, nd, n)
                        for j, c, nd in alt.skipped
                        if j > i
                    ):
                        return alt
                node = node[comp]
                path += (comp,)
            elif isinstance(node, list) and _is_index(comp) and 0 <= int(comp) < len(node):
                node = node[int(comp)]
                path += (comp,)
            else:
                skipped += ((i, comp, node),)
            i += 1
        return Walk(path, skipped, key)

    def locate(
        self,
        loc: Iterable[str | int],
        *,
        key: bool = False,
        tags: Collection[int] | None = None,
    ) -> tuple[int, int]:
        """Where the deepest existing node along ``loc`` starts.

        Parameters
        ----------
        loc
            Keys and indices (see :meth:`walk` for what is skipped). For a field that is
            missing, this is the mapping that lacks it.
        key
            Locate the last mapping key on the path itself rather than its value (for
            an unknown key). Also implied by a ``'[key]'`` component.
        tags
            Positions of union tags in ``loc``, if known (see :meth:`walk`).

        Returns
        -------
        tuple of int
            1-based ``(line, column)``; ``(1, 1)`` if nothing is known.
        """
        w = self.walk(loc, tags=tags)
        if (key or w.key) and w.path and w.path in self._keys:
            return self._keys[w.path]
        return self._values.get(w.path, (1, 1))

    def field_path(self, loc: Iterable[str | int], *, tags: Collection[int] | None = None) -> Loc:
        """The user-facing path of ``loc``: the components found in the data, plus the last
        component if it is missing (a missing field), without union tags or model names.

        Parameters
        ----------
        loc
            Keys and indices, e.g. a pydantic error's ``loc``.
        tags
            Positions of union tags in ``loc``, if known (see :meth:`walk`).

        Returns
        -------
        tuple
            A data path, for :func:`format_path`.
        """
        loc = tuple(loc)
        w = self.walk(loc, tags=tags)
        if w.skipped:
            j, comp, node = w.skipped[-1]
            if _missing_last(j, comp, node, len(loc)) and (tags is None or j not in tags):
                return (*w.path, comp)
        return w.path

    def where(
        self,
        loc: Iterable[str | int] = (),
        *,
        key: bool = False,
        tags: Collection[int] | None = None,
    ) -> str:
        """``file:line:col`` of :meth:`locate` (just the name for data without positions)."""
        if not self.positions:
            return str(self.path)
        line, col = self.locate(loc, key=key, tags=tags)
        return f"{self.path}:{line}:{col}"

    def problem(self, loc: Iterable[str | int], message: str, *, key: bool = False) -> str:
        """One located report line: ``file:line:col: field.path: message``.

        Parameters
        ----------
        loc
            Where the problem is (keys and indices).
        message
            What is wrong, one line.
        key
            Point at the last key of the path rather than its value.

        Returns
        -------
        str
            The line; without the ``field.path:`` part for the top level.
        """
        loc = tuple(loc)
        dotted = format_path(self.field_path(loc))
        where = self.where(loc, key=key)
        return f"{where}: {dotted}: {message}" if dotted else f"{where}: {message}"


# --------------------------------------------------------------------------- parsing


class _Alias:
    """An alias in the composed graph, keeping where it was used (``*name``)."""

    __slots__ = ("anchor", "mark", "target")

    def __init__(self, target: Node, anchor: str, mark: yaml.Mark) -> None:
        self.target = target
        self.anchor = anchor
        self.mark = mark


class _AliasComposer(Composer):
    """A composer that keeps alias nodes (to locate and count them)."""

    def compose_node(self, parent: Node | None, index: Any) -> Any:
        if self.check_event(AliasEvent):  # type: ignore[attr-defined]  # the parser's
            event = self.get_event()  # type: ignore[attr-defined]
            if event.anchor not in self.anchors:
                raise ComposerError(
                    None, None, f"found undefined alias {event.anchor!r}", event.start_mark
                )
            return _Alias(self.anchors[event.anchor], event.anchor, event.start_mark)
        return super().compose_node(parent, index)


class _Loader(Reader, Scanner, Parser, _AliasComposer, SafeConstructor, Resolver):
    """PyYAML's pure-Python SafeLoader with the alias-keeping composer: its messages are
    the ones :func:`_syntax_message` rewrites."""

    def __init__(self, stream: str) -> None:
        Reader.__init__(self, stream)
        Scanner.__init__(self)
        Parser.__init__(self)
        _AliasComposer.__init__(self)
        SafeConstructor.__init__(self)
        Resolver.__init__(self)


try:  # libyaml's parser, when PyYAML was built with it
    from yaml.cyaml import CParser as _CParser  # type: ignore[attr-defined]
except ImportError:  # pragma: no cover - PyYAML without libyaml
    _CParser = None  # type: ignore[assignment, misc]

if _CParser is not None:

    class _FastLoader(_AliasComposer, _CParser, SafeConstructor, Resolver):
        """The same composer over libyaml's parser (events in C, about 5x faster on a
        large scene). A document it refuses is parsed again by :class:`_Loader`, whose
        message is the one reported."""

        def __init__(self, stream: str) -> None:
            _CParser.__init__(self, stream)
            _AliasComposer.__init__(self)
            SafeConstructor.__init__(self)
            Resolver.__init__(self)


def _compose(text: str) -> Node | None:
    """The node graph of ``text``: libyaml's parser when it accepts the document, else
    (and for the message of a refusal) PyYAML's own."""
    if _CParser is not None:
        fast = _FastLoader(text)
        try:
            return fast.get_single_node()
        except yaml.YAMLError:
            pass  # parsed again below: the pure-Python parser words the message
        finally:
            fast.dispose()
    loader = _Loader(text)  # checks for non-printable characters
    try:
        return loader.get_single_node()
    finally:
        loader.dispose()


class _Problem(Exception):
    """A located problem found while building the data (becomes a SpecError line)."""

    def __init__(self, pos: tuple[int, int], message: str) -> None:
        super().__init__(message)
        self.pos = pos
        self.message = message


def _pos(mark: yaml.Mark | None) -> tuple[int, int]:
    return (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)


def _show_tag(tag: str) -> str:
    if tag.startswith(_STD):
        return "!!" + tag[len(_STD) :]
    return tag if tag.startswith("!") else f"!<{tag}>"


def _kind(node: Any) -> str:
    if isinstance(node, _Alias):
        node = node.target
    if isinstance(node, MappingNode):
        return "mapping"
    if isinstance(node, SequenceNode):
        return "list"
    return {_NULL: "null", _BOOL: "boolean", _INT: "number", _FLOAT: "number"}.get(
        node.tag, "string"
    )


def _a(kind: str) -> str:
    """``'a list'``, ``'a mapping'``, ... but ``'null'``."""
    return kind if kind == "null" else f"a {kind}"


class _Builder:
    """Builds plain data from a composed node graph, recording positions by data path."""

    def __init__(self, max_alias_nodes: int) -> None:
        self.values: dict[Loc, tuple[int, int]] = {}
        self.keys: dict[Loc, tuple[int, int]] = {}
        self.max_alias_nodes = max_alias_nodes
        self.expanded = 0
        self.aliases: list[_Alias] = []  # aliases being expanded, outermost first
        self.active: set[int] = set()  # ids of collections being built (cycle check)
        self.constructor = yaml.constructor.SafeConstructor()

    def build(self, node: Any, path: Loc) -> Any:
        if isinstance(node, _Alias):
            if id(node.target) in self.active:
                raise _Problem(
                    _pos(node.mark),
                    f"recursive alias '*{node.anchor}': the anchor '&{node.anchor}' "
                    "contains itself",
                )
            self.aliases.append(node)
            try:
                return self._node(node.target, path, _pos(node.mark))
            finally:
                self.aliases.pop()
        return self._node(node, path, _pos(node.start_mark))

    def _node(self, node: Node, path: Loc, pos: tuple[int, int]) -> Any:
        if self.aliases:
            self.expanded += 1
            if self.expanded > self.max_alias_nodes:
                raise _Problem(
                    _pos(self.aliases[0].mark),
                    f"aliases expand to more than {self.max_alias_nodes} values; "
                    "refusing to read further (is this an alias bomb?)",
                )
        self.values[path] = pos
        if isinstance(node, ScalarNode):
            return self._scalar(node)
        if isinstance(node, SequenceNode):
            self._check_tag(node, _SEQ)
            self.active.add(id(node))
            try:
                return [self.build(child, (*path, i)) for i, child in enumerate(node.value)]
            finally:
                self.active.discard(id(node))
        if isinstance(node, MappingNode):
            self._check_tag(node, _MAP)
            self.active.add(id(node))
            try:
                return self._mapping(node, path)
            finally:
                self.active.discard(id(node))
        raise _Problem(_pos(node.start_mark), f"unexpected YAML node {type(node).__name__}")

    def _check_tag(self, node: Node, expected: str) -> None:
        if node.tag != expected:
            raise _Problem(
                _pos(node.start_mark), f"tag '{_show_tag(node.tag)}' is not allowed: {_PLAIN_DATA}"
            )

    def _scalar(self, node: ScalarNode) -> Any:
        tag = node.tag
        if tag not in _SCALAR_TAGS:
            raise _Problem(
                _pos(node.start_mark), f"tag '{_show_tag(tag)}' is not allowed: {_PLAIN_DATA}"
            )
        if tag in _TEXT_TAGS:
            return node.value
        if tag == _NULL:
            return None
        try:
            if tag == _BOOL:
                return self.constructor.construct_yaml_bool(node)
            if tag == _INT:
                return self.constructor.construct_yaml_int(node)
            return self.constructor.construct_yaml_float(node)
        except (ValueError, KeyError, IndexError, TypeError, OverflowError):
            # e.g. '!!float' with nothing after it, '!!int 1_' or '!!bool maybe'
            raise _Problem(
                _pos(node.start_mark), f"invalid {_show_tag(tag)} value {node.value!r}"
            ) from None

    def _key(self, knode: Any) -> str:
        target = knode.target if isinstance(knode, _Alias) else knode
        if not isinstance(target, ScalarNode):
            mark = knode.mark if isinstance(knode, _Alias) else knode.start_mark
            raise _Problem(
                _pos(mark), f"a mapping key must be a plain string, not {_a(_kind(target))}"
            )
        if target.tag not in _SCALAR_TAGS:
            raise _Problem(
                _pos(target.start_mark),
                f"tag '{_show_tag(target.tag)}' is not allowed: {_PLAIN_DATA}",
            )
        return str(target.value)

    def _mapping(self, node: MappingNode, path: Loc) -> dict[str, Any]:
        explicit: dict[str, Any] = {}
        merged: dict[str, Any] = {}
        merged_marks: tuple[dict[Loc, tuple[int, int]], dict[Loc, tuple[int, int]]] = ({}, {})
        merge_seen: tuple[int, int] | None = None
        # merge keys first: explicit keys override them wherever they are written
        for knode, vnode in node.value:
            if isinstance(knode, ScalarNode) and knode.tag == _MERGE:
                if merge_seen is not None:
                    raise _Problem(
                        _pos(knode.start_mark),
                        f"duplicate key '<<' (first defined at line {merge_seen[0]})",
                    )
                merge_seen = _pos(knode.start_mark)
                self._merge(vnode, path, merged, merged_marks)
        for knode, vnode in node.value:
            if isinstance(knode, ScalarNode) and knode.tag == _MERGE:
                continue
            key = self._key(knode)
            kpath = (*path, key)
            kpos = _pos(knode.mark if isinstance(knode, _Alias) else knode.start_mark)
            if key in explicit:
                first = self.keys[kpath][0]
                raise _Problem(kpos, f"duplicate key '{key}' (first defined at line {first})")
            self.keys[kpath] = kpos
            explicit[key] = self.build(vnode, kpath)
        n = len(path)
        for p, pos in merged_marks[0].items():
            if len(p) > n and p[n] not in explicit:
                self.values[p] = pos
        for p, pos in merged_marks[1].items():
            if len(p) > n and p[n] not in explicit:
                self.keys[p] = pos
        return {**{k: v for k, v in merged.items() if k not in explicit}, **explicit}

    def _merge(
        self,
        vnode: Any,
        path: Loc,
        merged: dict[str, Any],
        marks: tuple[dict[Loc, tuple[int, int]], dict[Loc, tuple[int, int]]],
    ) -> None:
        """Build the sources of a ``<<`` key into ``merged`` (first source wins)."""
        target = vnode.target if isinstance(vnode, _Alias) else vnode
        sources = target.value if isinstance(target, SequenceNode) else [vnode]
        if isinstance(target, SequenceNode) and isinstance(vnode, _Alias):
            self.aliases.append(vnode)  # items of an aliased list are expanded too
        try:
            for src in sources:
                src_node = src.target if isinstance(src, _Alias) else src
                if not isinstance(src_node, MappingNode):
                    mark = src.mark if isinstance(src, _Alias) else src.start_mark
                    raise _Problem(
                        _pos(mark),
                        f"a merge key '<<' needs a mapping or a list of mappings, "
                        f"not {_a(_kind(src_node))}",
                    )
                saved = self.values, self.keys
                self.values, self.keys = {}, {}
                try:
                    built = self.build(src, path)
                    new = self.values, self.keys
                finally:
                    self.values, self.keys = saved
                n = len(path)
                for key, value in built.items():
                    if key in merged:
                        continue
                    merged[key] = value
                    for mine, theirs in zip(marks, new, strict=True):
                        mine.update((p, q) for p, q in theirs.items() if len(p) > n and p[n] == key)
        finally:
            if isinstance(target, SequenceNode) and isinstance(vnode, _Alias):
                self.aliases.pop()


def _syntax_message(err: yaml.MarkedYAMLError, text: str) -> tuple[tuple[int, int], str]:
    """A one-line message and its position for a PyYAML scanner/parser/composer error."""
    problem = (err.problem or "").strip()
    context = (err.context or "").strip()
    pmark, cmark = err.problem_mark, err.context_mark
    pos = _pos(pmark or cmark)
    ctx_line = cmark.line + 1 if cmark is not None else None

    if problem == "found character '\\t' that cannot start any token" and pmark is not None:
        lines = text.splitlines()
        row = lines[pmark.line] if pmark.line < len(lines) else ""
        if row[: pmark.column].strip(" \t") == "":
            return pos, "found a tab character where indentation is expected (indent with spaces)"
        return pos, "found a tab character that cannot start a value (use spaces, or quote it)"
    m = re.fullmatch(r"found character '(.+)' that cannot start any token", problem)
    if m:
        return pos, f"found character '{m.group(1)}' that cannot start a value (quote the value)"
    if problem == "mapping values are not allowed here":
        return pos, (
            "a ':' is not allowed here (quote a value that contains ': ', or check the indentation)"
        )
    if problem == "could not find expected ':'" and cmark is not None:
        return _pos(cmark), "could not find the ':' after this key"
    if problem == "found unexpected end of stream" and "quoted scalar" in context:
        return _pos(cmark), "this quoted string is never closed"
    if problem.startswith("expected <block end>") and ctx_line is not None:
        what = "list" if "collection" in context or "sequence" in context else "mapping"
        return pos, (
            f"bad indentation: this line does not fit the {what} that starts at line {ctx_line}"
        )
    m = re.fullmatch(r"found undefined alias '(.+)'", problem)
    if m:
        return pos, f"unknown alias '*{m.group(1)}' (no anchor '&{m.group(1)}' before it)"
    m = re.fullmatch(r"found duplicate anchor '(.+)'; first occurrence", context)
    if m:
        return pos, f"duplicate anchor '&{m.group(1)}' (first defined at line {ctx_line})"
    if context == "expected a single document in the stream":
        return pos, "expected a single YAML document, but found another one ('---')"
    if context and ctx_line is not None:
        return pos, f"{problem} ({context} at line {ctx_line})"
    return pos, f"{problem} ({context})" if context else (problem or "invalid YAML")


def path_exists(path: Path) -> bool:
    """``path.exists()``, False for a name the system refuses (too long, a NUL...): a
    file named in a shot that cannot be there (Python < 3.12 raises OSError)."""
    try:
        return path.exists()
    except (OSError, ValueError):
        return False


def path_is_file(path: Path) -> bool:
    """``path.is_file()``, False for a name the system refuses (see :func:`path_exists`)."""
    try:
        return path.is_file()
    except (OSError, ValueError):
        return False


def parse_yaml(
    text: str, path: str | Path = "<string>", *, max_alias_nodes: int = DEFAULT_MAX_ALIAS_NODES
) -> LoadedYaml:
    """Parse YAML text into a :class:`LoadedYaml` (the work of :func:`load_yaml`).

    Parameters
    ----------
    text
        The document (already decoded).
    path
        The name used in messages and kept as ``LoadedYaml.path``.
    max_alias_nodes
        How many values aliases may expand to in total.

    Returns
    -------
    LoadedYaml

    Raises
    ------
    SpecError
        With one ``file:line:col: message`` line.
    """
    path = Path(path)

    def fail(pos: tuple[int, int], message: str) -> SpecError:
        return SpecError(f"{path}:{pos[0]}:{pos[1]}: {message}")

    if text.startswith("\ufeff"):
        text = text[1:]
    try:
        root = _compose(text)
    except yaml.MarkedYAMLError as err:
        raise fail(*_syntax_message(err, text)) from None
    except yaml.reader.ReaderError as err:
        before = text[: err.position]
        pos = (before.count("\n") + 1, err.position - (before.rfind("\n") + 1) + 1)
        char = err.character if isinstance(err.character, int) else ord(str(err.character))
        raise fail(pos, f"character U+{char:04X} is not allowed in a YAML file") from None
    except RecursionError:
        raise fail((1, 1), "the document is nested too deeply") from None

    if root is None or (isinstance(root, ScalarNode) and root.tag == _NULL and root.value == ""):
        raise fail((1, 1), "file is empty")
    if not isinstance(root, MappingNode):
        raise fail(
            _pos(root.start_mark), f"expected a mapping at the top level, found {_a(_kind(root))}"
        )
    builder = _Builder(max_alias_nodes)
    try:
        data = builder.build(root, ())
    except _Problem as p:
        raise fail(p.pos, p.message) from None
    except RecursionError:
        raise fail((1, 1), "the document is nested too deeply") from None
    return LoadedYaml(path, data, builder.values, builder.keys)


def load_yaml(
    path: str | Path,
    *,
    max_alias_nodes: int = DEFAULT_MAX_ALIAS_NODES,
    max_bytes: int | None = None,
) -> LoadedYaml:
    """Read a YAML file into plain data with the position of every key and value.

    Parameters
    ----------
    path
        The file; kept as given (relative stays relative) for messages.
    max_alias_nodes
        How many values aliases may expand to in total before the file is refused.
    max_bytes
        Largest file size accepted (None: no limit); checked before reading.

    Returns
    -------
    LoadedYaml
        ``.data`` (a dict), ``.path`` and ``.locate(loc)``.

    Raises
    ------
    SpecError
        One ``file:line:col: message`` line: file not found or unreadable, not UTF-8,
        empty, not a mapping at the top level, a YAML syntax error, a forbidden tag, a
        duplicate key, a recursive alias or an alias expansion beyond the limit.
    """
    path = Path(path)
    try:
        st = path.stat()
        if stat.S_ISDIR(st.st_mode):
            raise IsADirectoryError
        if not stat.S_ISREG(st.st_mode):  # a FIFO would block, /dev/zero never ends
            raise SpecError(f"{path}:1:1: not a regular file (a device, pipe or socket)")
        if max_bytes is not None and st.st_size > max_bytes:
            raise SpecError(
                f"{path}:1:1: file is {st.st_size / 2**20:.3g} MiB, over the limit of"
                f" {max_bytes / 2**20:.3g} MiB (--max-yaml-mb)"
            )
        with open(path, "rb") as fh:
            raw = fh.read(max_bytes + 1 if max_bytes is not None else -1)
        if max_bytes is not None and len(raw) > max_bytes:  # it grew while we looked
            raise SpecError(f"{path}:1:1: file is over the limit of {max_bytes} bytes")
    except FileNotFoundError:
        raise SpecError(f"{path}:1:1: file not found") from None
    except IsADirectoryError:
        raise SpecError(f"{path}:1:1: is a directory, not a file") from None
    except PermissionError:
        raise SpecError(f"{path}:1:1: permission denied") from None
    except OSError as err:
        raise SpecError(f"{path}:1:1: cannot read the file ({err.strerror or err})") from None
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise SpecError(f"{path}:1:1: file is UTF-16; save it as UTF-8")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        start = raw.rfind(b"\n", 0, err.start) + 1
        line = raw.count(b"\n", 0, err.start) + 1
        col = len(raw[start : err.start].decode("utf-8", "replace")) + 1
        bad = raw[err.start]
        raise SpecError(
            f"{path}:{line}:{col}: file is not valid UTF-8 (byte 0x{bad:02x}); save it as UTF-8"
        ) from None
    return parse_yaml(text, path, max_alias_nodes=max_alias_nodes)
