"""Node parameters declared from the core's parameter dataclasses, validated on every change.

A parameter is described once, on its dataclass field (:func:`motoabs_ros.config.param`);
here that becomes a ``ParameterDescriptor`` with its range. The set-parameters callback is
registered before anything is declared. A change is checked against its own type and range,
then against the whole configuration it would produce; if either fails, the change is
refused with the reason and the node keeps its old value.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any, Generic, TypeVar

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
    SetParametersResult,
)
from rclpy.exceptions import (
    InvalidParameterTypeException,
    InvalidParameterValueException,
    ParameterUninitializedException,
)
from rclpy.node import Node
from rclpy.parameter import Parameter

from ..config import STRINGS, Layout, check_known, check_value, lookup_spec
from ..errors import ConfigError

C = TypeVar("C")

_PTYPES: dict[Any, int] = {
    float: ParameterType.PARAMETER_DOUBLE,
    int: ParameterType.PARAMETER_INTEGER,
    bool: ParameterType.PARAMETER_BOOL,
    str: ParameterType.PARAMETER_STRING,
    STRINGS: ParameterType.PARAMETER_STRING_ARRAY,
}
_RCLPY_TYPES: dict[Any, Parameter.Type] = {
    float: Parameter.Type.DOUBLE,
    int: Parameter.Type.INTEGER,
    bool: Parameter.Type.BOOL,
    str: Parameter.Type.STRING,
    STRINGS: Parameter.Type.STRING_ARRAY,
}
_TYPE_WORDS: dict[Any, str] = {
    float: "a double (write it with a decimal point)",
    int: "an integer",
    bool: "true or false",
    str: "a string",
    STRINGS: "a list of strings",
}


def descriptor(
    name: str, typ: type, meta: Mapping[str, Any], read_only: bool = False
) -> ParameterDescriptor:
    """The ParameterDescriptor of one field: description, type, range or accepted values."""
    d = ParameterDescriptor(
        name=name, type=_PTYPES[typ], description=meta.get("description", ""), read_only=read_only
    )
    lo, hi, choices = meta.get("lo"), meta.get("hi"), meta.get("choices")
    if typ is float and (lo is not None or hi is not None):
        d.floating_point_range = [
            FloatingPointRange(
                from_value=-math.inf if lo is None else float(lo),
                to_value=math.inf if hi is None else float(hi),
                step=0.0,
            )
        ]
    elif typ is int and (lo is not None or hi is not None):
        d.integer_range = [
            IntegerRange(
                from_value=-(2**63) if lo is None else int(lo),
                to_value=2**63 - 1 if hi is None else int(hi),
                step=0,
            )
        ]
    if choices:
        d.additional_constraints = f"one of: {', '.join(choices)}"
    return d


#: Keyword arguments of every node's ``Node.__init__``: rclpy declares whatever the parameter
#: files and ``-p`` give, so that :class:`NodeParams` can list them by the public API (rclpy has
#: no public accessor of the overrides) before declaring each again with its descriptor.
NODE_OPTIONS: dict[str, Any] = {"automatically_declare_parameters_from_overrides": True}


def _rclpy_own(name: str) -> bool:
    """A parameter rclpy declares itself (sim time, the type description service, QoS
    overrides)."""
    return name in ("use_sim_time", "start_type_description_service") or name.startswith(
        "qos_overrides."
    )


class NodeParams(Generic[C]):
    """The parameters of one node: declared from ``layout``, validated as a whole by ``build``.

    ``build(flat)`` turns the flat values into the node's configuration object (raising
    ConfigError); ``apply(config, changed)`` hands an accepted change to the node.
    """

    def __init__(
        self,
        node: Node,
        layout: Layout,
        defaults: Mapping[str, Any],
        build: Callable[[dict], C],
        apply: Callable[[C, set[str]], None] | None = None,
    ) -> None:
        self.node = node
        self.layout = layout
        self._build = build
        self._apply = apply
        self._declaring = True
        self._pending: C | None = None
        self._refused = ""  # the reason of the last refusal
        self.values: dict[str, Any] = {}
        node.add_on_set_parameters_callback(self._on_set)
        node.add_post_set_parameters_callback(self._on_post_set)
        # What the files and -p gave, as rclpy declared it on its own (NODE_OPTIONS): read by the
        # public API, then declared again below with its descriptor and checked.
        given = {
            n: node.get_parameter(n).value
            for n in node.list_parameters([], 0).names
            if not _rclpy_own(n)
        }
        unknown = sorted(n for n in given if lookup_spec(n, layout) is None)
        if unknown:  # a typo in a parameter file is refused, not ignored
            check_known(dict.fromkeys(unknown), layout)
        names = sorted(set(defaults) | set(given))
        for name in names:
            spec = lookup_spec(name, layout)
            if spec is None:
                continue
            typ, meta = spec
            if name in given:
                node.undeclare_parameter(name)  # declared without a descriptor
            default = defaults.get(name, _RCLPY_TYPES[typ])
            try:
                # the file's value, if any, overrides the default here (rclpy's own rule)
                node.declare_parameter(name, default, descriptor(name, typ, meta, apply is None))
            except InvalidParameterTypeException:
                got = given[name]  # the offending file value
                hint = (
                    " (YAML reads on/off/yes/no as booleans: quote it)"
                    if typ is str and isinstance(got, bool)
                    else ""
                )
                raise ConfigError(
                    f"{name}: expected {_TYPE_WORDS[typ]}{hint}, got {type(got).__name__} {got!r}"
                ) from None
            except InvalidParameterValueException:
                if not self._refused and name in given:  # refused by rclpy's own range check
                    check_value(name, given[name], typ, meta)  # raises, saying why
                raise ConfigError(self._refused or f"{name}: refused") from None
        self._declaring = False
        for name in names:
            try:
                self.values[name] = node.get_parameter(name).value
            except ParameterUninitializedException:
                raise ConfigError(f"{name}: missing; set it in the parameter file") from None
        self.config: C = build(dict(self.values))

    def _on_set(self, params: list[Parameter]) -> SetParametersResult:
        """Refuse a value that is off in itself or that makes the configuration invalid."""
        candidate = dict(self.values)
        for p in params:
            spec = lookup_spec(p.name, self.layout)
            if spec is None:
                continue  # rclpy's own (use_sim_time, ...)
            try:
                candidate[p.name] = check_value(p.name, p.value, *spec)
            except ConfigError as exc:
                self._refused = str(exc)
                return SetParametersResult(successful=False, reason=self._refused)
        if self._declaring:
            return SetParametersResult(successful=True)
        try:
            self._pending = self._build(candidate)
        except ConfigError as exc:
            self._refused = str(exc)
            return SetParametersResult(successful=False, reason=self._refused)
        return SetParametersResult(successful=True)

    def _on_post_set(self, params: list[Parameter]) -> None:
        """Take an accepted change."""
        if self._declaring or self._pending is None:
            return
        changed = {p.name for p in params if lookup_spec(p.name, self.layout) is not None}
        for p in params:
            if p.name in changed:
                self.values[p.name] = p.value
        self.config, self._pending = self._pending, None
        if self._apply is not None:
            self._apply(self.config, changed)
