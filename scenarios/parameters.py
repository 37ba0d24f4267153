"""The parameters a sweep or a tune may vary, for any system, from its declaration alone.

A system declares (:class:`scenarios.system.System`) the frozen dataclass of
its plant options, each scenario's options dataclass and ``settings(controller,
gains_name)``, which gives a controller's settings as a (nested) frozen
dataclass.  This module names every field of those three and replaces them
by value (``dataclasses.replace``, recursively), with typed coercion and
one-line errors that name the unknown parameter and list the known ones.

Names
-----
=================================  ===================================================================
``plant.<field>``                  a field of ``System.plant_options``
``options.<field>``                a field of the scenario's options
``<controller>.<path>``            a field of ``System.settings(controller)``; a field that holds a
                                   dataclass is a group, walked recursively: ``<controller>.<field>.<field>``
                                   (``systems.boom.controllers.vdc.gains.k_mb``, ``vdc.cylinder.k_x_m``, ``p.gains.kp_v_per_m``)
``<controller>.<leaf>``            short form of the above where the leaf's name occurs once in that
                                   controller's settings (``vdc.k_mb``, ``p.kp_v_per_m``)
``run.duration_s``                 the simulated time (s)
``run.adapt``                      the controller's parameter adaptation (systems with
                                   ``adaptive_controllers``), bool
``debug.fail``                     a truthy value makes the variant raise (tests)
=================================  ===================================================================

plus the system's own aliases (``System.sweep.aliases``: alias → one of the
names above, e.g. the boom's ``hydraulics.bulk_modulus_pa`` for
``plant.bulk_modulus_pa``).  A settings field whose value is ``None`` and
whose type is a dataclass (a design left to the controller's default) is not
a parameter: it has no scalar to set.

Coercion (:func:`coerce`): the field's annotation (or, if it cannot be
resolved, the type of its current value) decides: an integral float becomes
an ``int`` for an integer field, an ``int`` a ``float`` for a float field, a
list a tuple; a bool is never taken for a number nor a number for a bool;
``None`` only where the annotation allows it.  The dataclass's own
``__post_init__`` then checks the value's range.

After a replacement, a settings class may relabel itself: if it defines
``after_replace(changed)`` (``changed``: the frozenset of dotted field paths
that were set), :func:`replace_paths` returns what that gives (the boom's
VDC settings mark a changed signal conditioning ``custom``).

Settings files
--------------
:func:`write_settings_file` writes a controller's settings as the fields
that differ from a reference, in TOML, nested tables for nested dataclasses::

    controller = "vdc"
    base = "tuned"          # the gain set the values change (optional)
    name = "cma"            # changed top-level fields
    [gains]                 # changed fields of the nested dataclass ``gains``
    k_mb = 3500.0
    [tuning]                # free-form metadata, ignored when read
    best_fitness = 1.25

:func:`load_settings_file` reads it back against ``settings(controller, base)``.
"""

from __future__ import annotations

import contextvars
import dataclasses
import functools
import math
import os
import types
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

#: Groups of parameter names that are not a controller's.
PLANT, OPTIONS, RUN, DEBUG, SETTINGS = "plant", "options", "run", "debug", "settings"
_RESERVED = (PLANT, OPTIONS, RUN, DEBUG)


class UnknownParameter(ValueError):
    """A parameter name that the scenario's system does not have (one line, listing the known ones)."""


@dataclass(frozen=True)
class Parameter:
    """One parameter of a scenario.

    Attributes
    ----------
    name : str
        Canonical dotted name (``plant.tip_mass_kg``, ``systems.boom.controllers.vdc.gains.k_mb``).
    group : str
        ``plant``, ``options``, ``settings``, ``run`` or ``debug``.
    path : tuple of str
        The field path inside the group's object (the plant options, the
        scenario options or the controller's settings).
    controller : str or None
        The controller whose settings hold it (``settings`` only).
    default : object
        Its value in the defaults (the controller's default settings).
    types : tuple of type
        The runtime types its annotation allows (empty: any).
    aliases : tuple of str
        Other names accepted for it.
    """

    name: str
    group: str
    path: tuple[str, ...]
    controller: str | None = None
    default: Any = None
    types: tuple[type, ...] = ()
    aliases: tuple[str, ...] = ()

    @property
    def numeric(self) -> bool:
        """Whether it takes a real number (int or float, not bool): what a tune may search."""
        return any(t in (int, float) for t in self.types) and bool not in self.types

    @property
    def integer(self) -> bool:
        return int in self.types and float not in self.types and bool not in self.types

    def type_name(self) -> str:
        return _type_names(self.types)


# -- field types and coercion ------------------------------------------------------------------------------


def _runtime_types(hint) -> tuple[type, ...]:
    """The runtime classes an annotation allows (``float | None`` -> (float, NoneType))."""
    if hint is None or hint is type(None):
        return (type(None),)
    if hint is Any:
        return ()
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        out: tuple[type, ...] = ()
        for arg in typing.get_args(hint):
            sub = _runtime_types(arg)
            if not sub:
                return ()
            out += tuple(t for t in sub if t not in out)
        return out
    if origin is typing.Literal:
        return tuple(dict.fromkeys(type(a) for a in typing.get_args(hint)))
    if origin is not None:
        return (origin,) if isinstance(origin, type) else ()
    return (hint,) if isinstance(hint, type) else ()


@functools.lru_cache(maxsize=None)
def _hints(cls: type) -> dict[str, tuple[type, ...]]:
    try:
        hints = typing.get_type_hints(cls)
    except Exception:  # noqa: BLE001 - an annotation that does not resolve: fall back to the values' types
        return {}
    return {name: _runtime_types(h) for name, h in hints.items()}


def field_types(obj, name: str) -> tuple[type, ...]:
    """The runtime types the field ``name`` of the dataclass (instance or class) ``obj`` allows."""
    cls = obj if isinstance(obj, type) else type(obj)
    found = _hints(cls).get(name)
    if found:
        return found
    if not isinstance(obj, type):
        return (type(getattr(obj, name)),)
    f = {f.name: f for f in dataclasses.fields(cls)}[name]
    if f.default is not dataclasses.MISSING:
        return (type(f.default),)
    return ()


def _type_names(allowed: tuple[type, ...]) -> str:
    names = ["none" if t is type(None) else t.__name__ for t in allowed]
    return " or ".join(names) if names else "any value"


def coerce(value, allowed: tuple[type, ...], current=None, *, where: str):
    """``value`` as a value of a field of the types ``allowed`` (see the module docstring); ``ValueError``."""
    if isinstance(value, np.generic):
        value = value.item()
    if not allowed:
        return value
    bad = ValueError(f"{where} must be {_type_names(allowed)}, got {value!r}")
    if value is None:
        if type(None) in allowed:
            return None
        raise bad
    if isinstance(value, bool):
        if bool in allowed:
            return value
        raise bad
    if isinstance(value, int) and int not in allowed and float in allowed:
        return float(value)
    if isinstance(value, float) and float not in allowed and int in allowed:
        if math.isfinite(value) and value.is_integer():
            return int(value)
        raise ValueError(f"{where} must be an integer, got {value!r}")
    if isinstance(value, (list, tuple)) and tuple in allowed:
        items = tuple(v.item() if isinstance(v, np.generic) else v for v in value)
        if isinstance(current, tuple) and current and all(isinstance(c, float) for c in current):
            if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in items):
                raise bad
            items = tuple(float(v) for v in items)
        return items
    if isinstance(value, tuple(t for t in allowed if t is not type(None))):
        if isinstance(value, int) and bool in allowed and int not in allowed and float not in allowed:
            raise bad
        return value
    raise bad


# -- walking and replacing dataclasses ---------------------------------------------------------------------


def _is_instance(value) -> bool:
    return dataclasses.is_dataclass(value) and not isinstance(value, type)


def leaves(obj, prefix: tuple[str, ...] = ()) -> list[tuple[tuple[str, ...], Any, tuple[type, ...]]]:
    """``(path, value, types)`` of every settable field of the dataclass ``obj``, nested ones walked.

    A field holding a dataclass instance is walked, not listed; a ``None``
    field whose annotation is a dataclass (nothing scalar to set) is left out.
    """
    out = []
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        path = prefix + (f.name,)
        if _is_instance(value):
            out += leaves(value, path)
            continue
        allowed = field_types(obj, f.name)
        if value is None and any(dataclasses.is_dataclass(t) for t in allowed):
            continue
        out.append((path, value, allowed))
    return out


def replace_fields(obj, values: Mapping[str, Any], what: str):
    """``obj`` (a frozen dataclass) with the top-level fields ``values`` replaced, each coerced to its type.

    An unknown field is a one-line ``ValueError`` naming it and the known ones.
    """
    if not isinstance(values, Mapping):
        raise ValueError(f"[{what}] must be a table")
    known = [f.name for f in dataclasses.fields(obj)]
    unknown = sorted(set(values) - set(known))
    if unknown:
        raise ValueError(f"unknown {what} field(s) {', '.join(unknown)}; known: {', '.join(known)}")
    changes = {k: coerce(v, field_types(obj, k), getattr(obj, k), where=f"{what}.{k}") for k, v in values.items()}
    return dataclasses.replace(obj, **changes)


def replace_paths(obj, values: Mapping[str, Any], what: str = "settings"):
    """``obj`` with the fields at the dotted paths ``values`` (``gains.k_mb``) replaced, recursively.

    Every value is coerced (:func:`coerce`); an unknown path is a one-line
    ``ValueError`` naming it and the known fields at that level.  Then
    ``obj.after_replace(changed)`` is applied if the class defines it.
    """
    if not values:
        return obj
    new = _replace_nested(obj, {tuple(k.split(".")): v for k, v in values.items()}, what)
    hook = getattr(new, "after_replace", None)
    if callable(hook):
        new = hook(frozenset(values))
    return new


def _replace_nested(obj, values: dict[tuple[str, ...], Any], what: str, prefix: tuple[str, ...] = ()):
    known = [f.name for f in dataclasses.fields(obj)]
    top: dict[str, Any] = {}
    nested: dict[str, dict[tuple[str, ...], Any]] = {}
    for path, value in values.items():
        head = path[0]
        if head not in known:
            full = ".".join(prefix + path)
            listed = ", ".join(".".join(prefix + (k,)) for k in known)
            raise ValueError(f"unknown {what} field {full!r}; known: {listed}")
        if len(path) == 1:
            top[head] = value
        else:
            nested.setdefault(head, {})[path[1:]] = value
    changes = {}
    for head, sub in nested.items():
        current = getattr(obj, head)
        where = ".".join((what,) + prefix + (head,))
        if head in top or not _is_instance(current):
            raise ValueError(f"{where} has no fields to set (it is {type(current).__name__})")
        changes[head] = _replace_nested(current, sub, what, prefix + (head,))
    for head, value in top.items():
        current = getattr(obj, head)
        where = ".".join((what,) + prefix + (head,))
        if _is_instance(current) and not _is_instance(value):
            sub = [".".join(prefix + (head,) + p) for p, _, _ in leaves(current)]
            raise ValueError(f"{where} is a group; set its fields: {', '.join(sub)}")
        changes[head] = coerce(value, field_types(obj, head), current, where=where)
    return dataclasses.replace(obj, **changes)


def get_path(obj, path: str | tuple[str, ...]):
    """The value at a dotted path of a (nested) dataclass."""
    for part in (path.split(".") if isinstance(path, str) else path):
        obj = getattr(obj, part)
    return obj


# -- the parameters of a scenario --------------------------------------------------------------------------


def _dataclass_fields(cls) -> list[Parameter]:
    if cls is None or not dataclasses.is_dataclass(cls):
        return []
    out = []
    for f in dataclasses.fields(cls):
        default = f.default if f.default is not dataclasses.MISSING else (
            f.default_factory() if f.default_factory is not dataclasses.MISSING else None)
        out.append(((f.name,), default, field_types(cls, f.name)))
    return out


@functools.lru_cache(maxsize=None)
def _parameters(scenario: str) -> dict[str, Parameter]:
    from scenarios.registry import SCENARIOS, system_of

    system = system_of(scenario)
    found: list[Parameter] = []
    for path, default, allowed in _dataclass_fields(system.plant_options):
        found.append(Parameter(f"{PLANT}.{path[0]}", PLANT, path, None, default, allowed))
    for path, default, allowed in _dataclass_fields(SCENARIOS[scenario].options):
        found.append(Parameter(f"{OPTIONS}.{path[0]}", OPTIONS, path, None, default, allowed))
    found.append(Parameter(f"{RUN}.duration_s", RUN, ("duration_s",), None, None, (float, type(None))))
    if system.adaptive_controllers:
        found.append(Parameter(f"{RUN}.adapt", RUN, ("adapt",), None, False, (bool,)))
    if system.settings is not None:
        for controller in system.controllers:
            if controller in _RESERVED:
                raise ValueError(f"system {system.name!r}: a controller may not be named {controller!r}")
            try:
                settings = system.settings(controller, None)
            except ValueError:  # a controller without default settings has no settings parameters
                continue
            if settings is None or not _is_instance(settings):
                continue
            items = leaves(settings)
            count: dict[str, int] = {}
            for path, _, _ in items:
                count[path[-1]] = count.get(path[-1], 0) + 1
            for path, value, allowed in items:
                short = (f"{controller}.{path[-1]}",) if len(path) > 1 and count[path[-1]] == 1 else ()
                found.append(Parameter(f"{controller}.{'.'.join(path)}", SETTINGS, path, controller, value,
                                       allowed, short))
    found.append(Parameter(f"{DEBUG}.fail", DEBUG, ("fail",), None, False, ()))
    table = {p.name: p for p in found}
    declared: dict[str, list[str]] = {}
    for alias, target in dict(getattr(getattr(system, "sweep", None), "aliases", {}) or {}).items():
        if target not in table:
            raise ValueError(f"system {system.name!r}: alias {alias!r} names no parameter ({target!r})")
        declared.setdefault(target, []).append(alias)
    names = set(table)
    out = {}
    for name, p in table.items():
        aliases = tuple(a for a in p.aliases if a not in names) + tuple(declared.get(name, ()))
        out[name] = dataclasses.replace(p, aliases=aliases)
    return out


def parameters(scenario: str) -> dict[str, Parameter]:
    """Canonical name → :class:`Parameter` of every parameter a sweep of ``scenario`` may vary."""
    return dict(_parameters(scenario))


def known_names(scenario: str, *, aliases: bool = True) -> list[str]:
    """Every name a sweep of ``scenario`` accepts: the canonical names, then (``aliases``) the other names."""
    table = _parameters(scenario)
    names = list(table)
    if aliases:
        names += [a for p in table.values() for a in p.aliases]
    return names


def _index(scenario: str) -> dict[str, Parameter]:
    table = _parameters(scenario)
    out = dict(table)
    for p in table.values():
        for a in p.aliases:
            out.setdefault(a, p)
    return out


def resolve(name: str, scenario: str) -> Parameter:
    """The :class:`Parameter` called ``name`` (canonical or alias); :class:`UnknownParameter` otherwise."""
    index = _index(scenario)
    found = index.get(name)
    if found is None:
        import difflib

        close = difflib.get_close_matches(name, list(index), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise UnknownParameter(f"unknown parameter {name!r} for {scenario}{hint}; known: {describe_known(scenario)}")
    return found


def describe_known(scenario: str) -> str:
    """The known names, grouped: ``plant.{a, b}, options.{c}, systems.boom.controllers.vdc.gains.{...}, ...``, then the aliases."""
    table = _parameters(scenario)
    groups: dict[str, list[str]] = {}
    for name in table:
        head, _, leaf = name.rpartition(".")
        groups.setdefault(head, []).append(leaf)
    parts = [f"{head}.{leaf[0]}" if len(leaf) == 1 else f"{head}.{{{', '.join(leaf)}}}"
             for head, leaf in groups.items()]
    text = ", ".join(parts)
    short = list(dict.fromkeys(p.controller for p in table.values()
                               if p.controller is not None and f"{p.controller}.{p.path[-1]}" in p.aliases))
    declared = [a for p in table.values() for a in p.aliases
                if not (p.controller is not None and a == f"{p.controller}.{p.path[-1]}")]
    if short:
        text += f"; short forms {', '.join(f'{c}.<leaf>' for c in short)} where the leaf's name is unique"
    if declared:
        text += f"; aliases: {', '.join(declared)}"
    return text


# -- settings files ---------------------------------------------------------------------------------------


def _toml(value) -> str:
    import json

    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
        return repr(value)
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    if value is None:
        raise ValueError("TOML has no null: a settings field set to None cannot be written")
    return json.dumps(str(value))


def changed_fields(settings, reference) -> dict[str, Any]:
    """Dotted path → value of every leaf of ``settings`` that differs from ``reference``'s."""
    ref = {p: v for p, v, _ in leaves(reference)}
    return {".".join(p): v for p, v, _ in leaves(settings) if ref.get(p, object()) != v}


def write_settings_file(path: str | os.PathLike, settings, reference, *, controller: str,
                        base: str | None = None, tuning: Mapping[str, Any] | None = None) -> Path:
    """Write the fields of ``settings`` that differ from ``reference`` (see the module docstring)."""
    changed = changed_fields(settings, reference)
    lines = [f"controller = {_toml(controller)}"]
    if base is not None:
        lines.append(f"base = {_toml(base)}")
    tables: dict[str, list[str]] = {}
    for key, value in changed.items():
        head, _, leaf = key.rpartition(".")
        if head:
            tables.setdefault(head, []).append(f"{leaf} = {_toml(value)}")
        else:
            lines.append(f"{leaf} = {_toml(value)}")
    for head, rows in tables.items():
        lines.append(f"\n[{head}]")
        lines += rows
    if tuning:
        lines.append("\n[tuning]")
        lines += [f"{k} = {_toml(v)}" for k, v in tuning.items()]
    from scenarios.output import write_file

    p = Path(path)
    write_file(p, "\n".join(lines) + "\n", what="gain-set file")  # beside, then renamed; no link followed
    return p


def is_settings_file(name: object) -> bool:
    """``name`` reads as a path to a settings file (``.toml``/``.json``, a path, or an existing file)."""
    if not isinstance(name, (str, os.PathLike)):
        return False
    text = os.fspath(name)
    return text.endswith((".toml", ".json")) or os.sep in text or Path(text).is_file()


def _flatten(data: Mapping, prefix: str = "") -> dict[str, Any]:
    out = {}
    for k, v in data.items():
        key = f"{prefix}{k}"
        if isinstance(v, Mapping):
            out.update(_flatten(v, key + "."))
        else:
            out[key] = v
    return out


def read_table(path: str | os.PathLike, what: str) -> tuple[Path, dict]:
    """(the path, its top-level table) of a TOML or JSON file (``.json``: JSON); one-line errors naming ``what``."""
    import json
    import tomllib

    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ValueError(f"cannot read {what} {os.fspath(path)}: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"{what} {p}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    try:
        data = json.loads(text) if p.suffix == ".json" else tomllib.loads(text)
    except (ValueError, tomllib.TOMLDecodeError) as exc:
        raise ValueError(f"{what} {p}: not valid {'JSON' if p.suffix == '.json' else 'TOML'}: "
                         f"{' '.join(str(exc).split())}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{what} {p}: expected a table at the top")
    return p, dict(data)


def load_settings_file(path: str | os.PathLike, controller: str, settings: Callable[[str, str | None], Any]):
    """The settings a :func:`write_settings_file` file describes: ``settings(controller, base)`` changed.

    ``controller`` must be the file's; unknown fields are one-line errors naming the known ones.  A
    ``name`` label field the file does not set is the file's stem.
    """
    p, data = read_table(path, "settings file")
    data.pop("tuning", None)
    if data.pop("controller", None) != controller:
        raise ValueError(f"settings file {p} is not for the {controller} controller")
    base = data.pop("base", None)
    chain = _LOADING.get()
    here = os.path.realpath(p)
    if here in chain:  # a file whose base is itself (or a file that leads back to it)
        raise ValueError(f"settings file {p}: its base leads back to {p} (a cycle); name a gain set or another file")
    token = _LOADING.set(chain | {here})
    try:
        start = settings(controller, base)
        changes = _flatten(data)
        names = {f.name: getattr(start, f.name) for f in dataclasses.fields(start)}
        if "name" not in changes and isinstance(names.get("name"), str):
            changes["name"] = p.stem  # the label of the run: the file's stem unless it names itself
        return replace_paths(start, changes, what=controller)
    except ValueError as exc:
        text = " ".join(str(exc).split())
        raise ValueError(text if text.startswith("settings file ") else f"settings file {p}: {text}") from None
    finally:
        _LOADING.reset(token)


#: The settings files being read (their real paths), for the cycle check of :func:`load_settings_file`.
_LOADING: contextvars.ContextVar[frozenset] = contextvars.ContextVar("flexboom_settings_files", default=frozenset())
