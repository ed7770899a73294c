"""Typed parameter sets read from ROS 2 parameter files.

Every physical constant, gain and scenario value lives in ``config/*.yaml``
in the ROS 2 parameter-file format (``node: ros__parameters: ...``). This
module turns the flat parameter names (``bike.mass_kg``) into frozen
dataclasses and validates them. Each dataclass field carries its
description and range (:func:`param`), which the ROS nodes reuse for their
``ParameterDescriptor``\\ s, so a parameter is described in one place only.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import math
import re
import stat
import typing
from collections.abc import Mapping, Sequence
from dataclasses import field
from pathlib import Path
from typing import Any, TypeVar, cast

import yaml

from .errors import ConfigError

T = TypeVar("T")

CONFIG_DIR = Path(__file__).resolve().parent.parent / "config"


def param(
    description: str,
    lo: float | None = None,
    hi: float | None = None,
    choices: tuple[str, ...] | None = None,
) -> Any:
    """A dataclass field with the description and range a parameter is declared with (no default:
    every value comes from a parameter file)."""
    return field(metadata={"description": description, "lo": lo, "hi": hi, "choices": choices})


#: libyaml's parser where PyYAML has it (several times faster), the pure-Python one otherwise.
_SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


#: The largest parameter or campaign file read (the shipped ones are a few KB): a device or a
#: runaway file is refused, not read into memory.
MAX_FILE_BYTES = 1 << 20


class _ParamLoader(_SafeLoader):  # type: ignore[misc, valid-type]
    """YAML loader that types scalars as the ROS 2 parameter parser does (``1.0e7`` a double;
    ``1_60.0`` or ``34:08``, which YAML 1.1 reads as numbers, stay text, as rcl reads them), and
    refuses a key given twice in one mapping (YAML would silently keep the last) and a key that
    is not a name (``? [a, b]``)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise yaml.constructor.ConstructorError(
                    None, None, "a key that is not a name (a list or mapping); write a name",
                    key_node.start_mark,
                )  # fmt: skip
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r}; keep one", key_node.start_mark
                )
            seen.add(key)
        return dict(super().construct_mapping(node, deep=deep))


# rcl types a scalar by what strtol and strtod read whole: YAML 1.1's other number forms
# (underscores, base 60, 0o/0b) are text there, so they are text here; ints and doubles as rcl.
_ParamLoader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag not in (
        "tag:yaml.org,2002:int", "tag:yaml.org,2002:float")]
    for first, resolvers in _SafeLoader.yaml_implicit_resolvers.items()
}  # fmt: skip
_ParamLoader.add_implicit_resolver(
    "tag:yaml.org,2002:int", re.compile(r"^[-+]?[0-9]+$"), list("-+0123456789")
)
_ParamLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9]+\.[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?
    |[-+]?[0-9]+[eE][-+]?[0-9]+
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def config_dir() -> Path:
    """The folder of the shipped parameter files (source tree or installed share/)."""
    if CONFIG_DIR.is_dir():
        return CONFIG_DIR
    try:  # installed by colcon: share/motoabs_ros/config
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory("motoabs_ros")) / "config"
    except Exception:  # noqa: BLE001 - ament index absent or package not indexed
        return CONFIG_DIR


def param_files(path: str | Path | Sequence[str | Path] | None, default: str) -> list[Path]:
    """The parameter files a loader reads, in order: ``path`` (one file, or several, each laid
    over the ones before it as ROS 2 reads several ``--params-file``), or the shipped
    ``config/<default>`` when none is given."""
    if path is None:
        return [config_dir() / default]
    if isinstance(path, (str, Path)):
        return [Path(path)]
    return [Path(p) for p in path] or [config_dir() / default]


def flatten(tree: Mapping[str, Any], prefix: str = "", where: str = "") -> dict[str, Any]:
    """Nested mapping -> {'a.b.c': value}, the way ROS 2 names nested parameters; a name given
    twice in two spellings (``bike.mass_kg:`` beside ``bike: {mass_kg: ...}``) is refused, as
    in one spelling (YAML would keep whichever came last)."""
    out: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        inner = flatten(value, name + ".", where) if isinstance(value, Mapping) else {name: value}
        for k, v in inner.items():
            if k in out:
                raise ConfigError(f"{where}{k}: given twice (once dotted, once nested); keep one")
            out[k] = v
    return out


#: Parameters rclpy itself declares on every node: a parameter file may set them.
ROS_OWN_PARAMETERS = ("use_sim_time", "start_type_description_service")


def read_yaml_file(path: Path, kind: str, missing_fix: str) -> Any:
    """The YAML document in ``path`` (a ``kind``: "parameter file", "campaign file"), or a
    one-line ConfigError naming what is wrong with it and the fix."""
    try:
        info = path.stat()
        if stat.S_ISDIR(info.st_mode):
            raise IsADirectoryError
        if not stat.S_ISREG(info.st_mode):
            raise ConfigError(
                f"{path}: not a regular file (a device, pipe or socket); pass a {kind} (YAML)"
            )
        if info.st_size > MAX_FILE_BYTES:
            raise ConfigError(
                f"{path}: {info.st_size} bytes; a {kind} is a few KB "
                f"({MAX_FILE_BYTES >> 20} MiB at most): pass the right file"
            )
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such {kind}; {missing_fix}") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: is a folder; pass a {kind} (YAML)") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not UTF-8 text; save the {kind} as UTF-8") from None
    except OSError as exc:
        raise ConfigError(
            f"{path}: cannot be read ({exc.strerror}); check the path and its permissions"
        ) from None
    try:
        for event in yaml.parse(text, Loader=_SafeLoader):  # before anything is built
            if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None):
                raise ConfigError(
                    f"{path} (line {event.start_mark.line + 1}): an anchor or alias ('&name', "
                    "'*name'), which ROS 2's parameter parser does not read; write the value out"
                )
        return yaml.load(text, Loader=_ParamLoader)  # noqa: S506 - safe loader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "not valid YAML"
        fix = "" if "; " in str(problem) else "; fix the syntax"  # ours name their own fix
        raise ConfigError(f"{path}{where}: {problem}{fix}") from None


def load_param_file(path: str | Path, node: str, layout: Layout | None = None) -> dict[str, Any]:
    """Read the ``ros__parameters`` of ``node`` from a ROS 2 parameter file, flattened.

    With ``layout``, a name that has no place in it is refused with the closest one it may
    have meant."""
    path = Path(path)
    doc = read_yaml_file(path, "parameter file", "pass an existing --params-file")
    if not isinstance(doc, Mapping):
        raise ConfigError(f"{path}: expected '{node}: ros__parameters: ...' at the top")
    # the node's own section, under any of the keys ROS 2 matches it by in any namespace
    keys = (f"/**/{node}", node, f"/{node}", "/**")
    section = next((doc[k] for k in keys if k in doc), None)
    if not isinstance(section, Mapping) or not isinstance(section.get("ros__parameters"), Mapping):
        raise ConfigError(
            f"{path}: no '{node}: ros__parameters:' section (or '/**/{node}:'); add it"
        )
    flat = flatten(section["ros__parameters"], where=f"{path}: ")
    if layout is not None:
        check_known(flat, layout, f"{path}: ")
    return flat


def check_known(flat: Mapping[str, Any], layout: Layout, where: str = "") -> None:
    """Every name must have a place in ``layout`` (or be one of rclpy's own); else one line with
    the closest known name."""
    for name in flat:
        if name in ROS_OWN_PARAMETERS or lookup_spec(name, layout) is not None:
            continue
        known = [f"{prefix}{leaf}" for prefix, cls in layout for leaf, _, _ in field_specs(cls)]
        # a name under a '*' segment (tyre.<surface>.) is matched with that segment as written
        parts = name.split(".")
        candidates = [
            k.replace("*", parts[1]) if "*" in k and len(parts) > 2 else k for k in known
        ]
        close = difflib.get_close_matches(name, candidates, n=1, cutoff=0.6)
        hint = f"; did you mean {close[0]!r}?" if close else "; remove it"
        raise ConfigError(f"{where}{name}: unknown parameter{hint}")


#: The type of a string-array parameter field (``topics: STRINGS = param(...)``).
STRINGS = tuple[str, ...]


def check_value(name: str, value: Any, typ: Any, meta: Mapping[str, Any]) -> Any:
    """Check one value against its declared type and range; return it or raise ConfigError."""
    if typ is float:
        if isinstance(value, bool) or not isinstance(value, float):
            hint = (
                f" (write {float(value)!r})"
                if isinstance(value, int) and not isinstance(value, bool)
                else ""
            )
            raise ConfigError(
                f"{name}: expected a double{hint}, got {type(value).__name__} {value!r}"
            )
        if not math.isfinite(value):
            raise ConfigError(f"{name}: expected a finite number, got {value!r}")
    elif typ is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{name}: expected an integer, got {type(value).__name__} {value!r}")
    elif typ is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{name}: expected true or false, got {value!r}")
    elif typ == STRINGS:
        if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
            raise ConfigError(
                f"{name}: expected a list of strings, got {type(value).__name__} {value!r}"
            )
        return tuple(value)
    elif typ is str:
        if not isinstance(value, str):
            hint = (
                " (YAML reads on/off/yes/no as booleans: quote it)"
                if isinstance(value, bool)
                else ""
            )
            raise ConfigError(
                f"{name}: expected a string{hint}, got {type(value).__name__} {value!r}"
            )
    lo, hi, choices = meta.get("lo"), meta.get("hi"), meta.get("choices")
    if lo is not None and value < lo or hi is not None and value > hi:
        raise ConfigError(f"{name}: {value!r} is out of range; accepted {lo} to {hi}")
    if choices is not None and value not in choices:
        raise ConfigError(f"{name}: unknown value {value!r}; accepted: {', '.join(choices)}")
    return value


def field_specs(cls: type, prefix: str = "") -> list[tuple[str, Any, Mapping[str, Any]]]:
    """(flat name, type, metadata) of every leaf field of a parameter dataclass."""
    return [(prefix + name, typ, meta) for name, typ, meta in _leaf_fields(cls)]


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    """The resolved field types of a dataclass (cached: resolving string annotations is slow)."""
    return typing.get_type_hints(cls)


@functools.cache
def _leaf_fields(cls: type) -> tuple[tuple[str, Any, Mapping[str, Any]], ...]:
    """The leaves of ``cls`` once: resolving the (string) annotations is slow, and they never
    change."""
    hints = _hints(cls)
    out: list[tuple[str, Any, Mapping[str, Any]]] = []
    for f in dataclasses.fields(cls):
        typ = hints[f.name]
        if dataclasses.is_dataclass(typ):
            out.extend(field_specs(typ, f.name + "."))  # type: ignore[arg-type]
        else:
            out.append((f.name, typ, f.metadata))
    return tuple(out)


#: Where each parameter dataclass sits in a node's flat names: ``("tyre.*.", TyreParams)``,
#: ``*`` standing for one name segment (a surface, a lever level).
Layout = tuple[tuple[str, type], ...]


def lookup_spec(name: str, layout: Layout) -> tuple[Any, Mapping[str, Any]] | None:
    """(type, metadata) of the flat parameter ``name`` under ``layout``, or None if it has no
    place."""
    for prefix, cls in layout:
        m = re.match(re.escape(prefix).replace(r"\*", r"[^.]+"), name)
        if m is None:
            continue
        for leaf, typ, meta in field_specs(cls):
            if leaf == name[m.end() :]:
                return typ, meta
    return None


def build(cls: type[T], flat: Mapping[str, Any], prefix: str = "", where: str = "") -> T:
    """Make the dataclass ``cls`` from flat parameters under ``prefix``; raise ConfigError if any
    is off."""
    hints = _hints(cast(type, cls))
    kwargs: dict[str, Any] = {}
    for f in dataclasses.fields(cast(Any, cls)):
        typ = hints[f.name]
        name = f"{prefix}{f.name}"
        if dataclasses.is_dataclass(typ):
            kwargs[f.name] = build(cast(type, typ), flat, name + ".", where)
            continue
        if name not in flat:
            raise ConfigError(
                f"{where}{name}: missing; add it ({f.metadata.get('description', '')})"
            )
        kwargs[f.name] = check_value(where + name, flat[name], typ, f.metadata)
    obj = cls(**kwargs)
    check = getattr(obj, "validate", None)
    if check is not None:
        check(where + prefix)
    return obj


def build_map(cls: type[T], flat: Mapping[str, Any], prefix: str, where: str = "") -> dict[str, T]:
    """Build one ``cls`` per name found under ``prefix`` (``tyre.asphalt.*`` -> {'asphalt':
    ...})."""
    names = sorted({key[len(prefix) :].split(".", 1)[0] for key in flat if key.startswith(prefix)})
    if not names:
        raise ConfigError(f"{where}{prefix}*: missing; add at least one entry")
    return {n: build(cls, flat, f"{prefix}{n}.", where) for n in names}


def choose(kind: str, value: str, accepted: Mapping[str, Any] | tuple[str, ...]) -> str:
    """Check a name against the accepted ones; raise a one-line ConfigError naming them."""
    if value not in accepted:
        raise ConfigError(f"{kind}: unknown value {value!r}; accepted: {', '.join(accepted)}")
    return value
