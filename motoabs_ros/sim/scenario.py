"""Scenarios as values: the road, start speed, rider input, controller, gains, faults and seed of
one stop, read from YAML, checked in one line, and applied to the shipped configuration.

A scenario is a flat mapping (nested YAML is flattened, as ROS 2 names parameters):

=========================  ====================================================================
``road``                   ``SURFACE[*SCALE][:LENGTH_M],...`` (model/road.py)
``mu_scale``               the grip of every segment times this
``v0_kmh``                 speed when the rider starts braking, km/h
``rider``                  a lever programme of the plant config (``lever.*``)
``rider_scale``            its pressures (peak and hold) times this: a harder or softer squeeze
``rider_programme.FIELD``  one field of the programme replaced (``ramp_s``, ``plateau_pa``, ...)
``controller``             smc_pwm, p1r4 or none (``off`` is accepted too)
``gains.NAME``             an ECU parameter replaced (``gains.smc_pwm.boundary``)
``faults``                 injected faults, ``TARGET:KIND[:ARG]@T_S;...``
``seed``, ``noise``        the sensor noise
=========================  ====================================================================
"""

from __future__ import annotations

import dataclasses
import difflib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..config import check_value, field_specs, flatten, read_yaml_file
from ..ecu.ecu import Ecu, EcuConfig, ecu_config_from_params
from ..errors import ConfigError
from ..model.hydraulics import LeverProgramme
from ..model.plant import PlantConfig, Scenario

#: The plain keys of a scenario and their types (prefixed keys: :data:`PREFIXES`).
KEYS: dict[str, type] = {
    "road": str,
    "mu_scale": float,
    "v0_kmh": float,
    "rider": str,
    "rider_scale": float,
    "controller": str,
    "faults": str,
    "seed": int,
    "noise": bool,
}
#: Keys that replace one field of something the configuration already holds.
RIDER_FIELD, GAIN = "rider_programme.", "gains."
PREFIXES = (RIDER_FIELD, GAIN)
#: A softer or harder squeeze than the programme's, within a human hand's reach of it.
RIDER_SCALE_RANGE = (0.1, 3.0)
#: The lever programme a scenario that changes its rider's input is run with.
CAMPAIGN_LEVER = "scenario_rider"


def _meta(key: str) -> Mapping[str, Any]:
    """The range a plain key is checked against (the plant's own where it has one)."""
    if key == "rider_scale":
        lo, hi = RIDER_SCALE_RANGE
        return {"lo": lo, "hi": hi}
    if key in Scenario.__dataclass_fields__:
        return Scenario.__dataclass_fields__[key].metadata
    return {}


def check_key(key: str, ecu: EcuConfig | None = None, where: str = "") -> None:
    """A key a scenario may hold, else one line with the closest one."""
    if key in KEYS:
        return
    if key.startswith(RIDER_FIELD):
        leaf = key[len(RIDER_FIELD) :]
        fields = [name for name, _, _ in field_specs(LeverProgramme)]
        if leaf in fields:
            return
        close = difflib.get_close_matches(leaf, fields, n=1)
        hint = f"; did you mean '{RIDER_FIELD}{close[0]}'?" if close else ""
        raise ConfigError(f"{where}{key}: the rider programme has no field {leaf!r}{hint}")
    if key.startswith(GAIN):
        leaf = key[len(GAIN) :]
        if ecu is None or leaf in ecu.flat and leaf != "controller":
            return
        close = difflib.get_close_matches(leaf, [k for k in ecu.flat if k != "controller"], n=1)
        hint = f"; did you mean '{GAIN}{close[0]}'?" if close else ""
        raise ConfigError(f"{where}{key}: the ECU config has no parameter {leaf!r}{hint}")
    close = difflib.get_close_matches(key, list(KEYS), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else f"; accepted: {', '.join(KEYS)}"
    raise ConfigError(f"{where}{key}: unknown scenario key{hint}")


def _rider_spec(leaf: str) -> tuple[Any, Mapping[str, Any]]:
    """(type, metadata) of one field of a lever programme."""
    return next((t, m) for n, t, m in field_specs(LeverProgramme) if n == leaf)


def spec_of(key: str, ecu: EcuConfig | None = None) -> tuple[Any, Mapping[str, Any]]:
    """(type, metadata) a scenario key's value is checked against (the key checked first); a
    gain takes the type of the ECU value it replaces (``object`` without an ECU config)."""
    check_key(key, ecu)
    if key in KEYS:
        return KEYS[key], _meta(key)
    if key.startswith(RIDER_FIELD):
        return _rider_spec(key[len(RIDER_FIELD) :])
    return (object, {}) if ecu is None else (type(ecu.flat[key[len(GAIN) :]]), {})


def check_entry(key: str, value: Any, ecu: EcuConfig | None = None, where: str = "") -> Any:
    """One scenario value checked against its key's type and range; returned as it is."""
    check_key(key, ecu, where)
    typ, meta = spec_of(key, ecu)
    return value if typ is object else check_value(where + key, value, typ, meta)


def check_scenario(values: Mapping[str, Any], ecu: EcuConfig, where: str = "") -> dict[str, Any]:
    """Every key and value of a scenario checked (not yet against each other: :func:`apply`)."""
    return {k: check_entry(k, v, ecu, where) for k, v in values.items()}


def defaults(plant: PlantConfig, ecu: EcuConfig) -> dict[str, Any]:
    """The scenario the configuration files hold, as scenario values."""
    sc = plant.scenario
    return {
        "road": plant.road.text(),
        "mu_scale": 1.0,  # the road's text carries the file's scale already
        "v0_kmh": sc.v0_kmh,
        "rider": sc.lever,
        "rider_scale": 1.0,
        "controller": ecu.controller,
        "faults": sc.faults,
        "seed": sc.seed,
        "noise": sc.noise,
    }


def _rider(plant: PlantConfig, values: Mapping[str, Any], where: str) -> LeverProgramme:
    """The lever programme of a scenario: the named one, scaled and with fields replaced."""
    name = values["rider"]
    if name not in plant.levers:
        raise ConfigError(
            f"{where}rider: unknown lever programme {name!r}; accepted: {', '.join(plant.levers)}"
        )
    prog = plant.levers[name]
    scale = values.get("rider_scale", 1.0)
    changes: dict[str, Any] = {}
    if scale != 1.0:
        changes = {"plateau_pa": prog.plateau_pa * scale, "hold_pa": prog.hold_pa * scale}
    changes.update(
        {k[len(RIDER_FIELD) :]: v for k, v in values.items() if k.startswith(RIDER_FIELD)}
    )
    if not changes:
        return prog
    for leaf, value in changes.items():
        _, meta = _rider_spec(leaf)
        check_value(f"{where}rider programme {leaf}", value, float, meta)
    new = dataclasses.replace(prog, **changes)
    new.validate(f"{where}rider programme ")
    return new


def configure(
    plant: PlantConfig, ecu: EcuConfig, values: Mapping[str, Any], where: str = ""
) -> tuple[PlantConfig, EcuConfig]:
    """The plant and ECU configs of a checked scenario (values not named keep the
    configuration's; the ECU config's controller is the scenario's). ConfigError (one line)
    when they do not fit together."""
    full = {**defaults(plant, ecu), **values}
    prog = _rider(plant, full, where)
    lever = full["rider"]
    if prog is not plant.levers[lever]:
        lever = CAMPAIGN_LEVER
        plant = dataclasses.replace(plant, levers={**plant.levers, lever: prog})
    try:
        cfg = plant.with_scenario(
            road=full["road"],
            mu_scale=full["mu_scale"],
            v0_kmh=full["v0_kmh"],
            lever=lever,
            seed=full["seed"],
            noise=full["noise"],
            faults=full["faults"],
        )
    except ConfigError as exc:
        raise ConfigError(f"{where}{exc}") from None
    gains = {k[len(GAIN) :]: v for k, v in full.items() if k.startswith(GAIN)}
    flat = {**ecu.flat, **gains, "controller": full["controller"]}
    if flat != ecu.flat:
        try:
            ecu = ecu_config_from_params(flat, ecu.source)
        except ConfigError as exc:
            raise ConfigError(f"{where}{exc}") from None
    return cfg, ecu


def apply(
    plant: PlantConfig, ecu: EcuConfig, values: Mapping[str, Any], where: str = ""
) -> tuple[PlantConfig, Ecu, str]:
    """:func:`configure`, with a fresh ECU of the scenario's controller and its name."""
    cfg, ecu = configure(plant, ecu, values, where)
    return cfg, ecu.make(), ecu.controller


def read_yaml(path: str | Path, top: str) -> Mapping[str, Any]:
    """The mapping under ``top:`` of a YAML file, or a one-line ConfigError."""
    path = Path(path)
    doc = read_yaml_file(path, f"{top} file", "check the path")
    if not isinstance(doc, Mapping) or not isinstance(doc.get(top), Mapping):
        raise ConfigError(f"{path}: expected '{top}:' with a mapping under it at the top")
    extra = [k for k in doc if k != top]
    if extra:
        raise ConfigError(f"{path}: unknown top-level key {extra[0]!r}; only '{top}:' belongs")
    section: Mapping[str, Any] = doc[top]
    return section


def load_scenario(path: str | Path, ecu: EcuConfig) -> dict[str, Any]:
    """A scenario file (``scenario: {road: ..., v0_kmh: ...}``), flattened and checked."""
    return check_scenario(flatten(read_yaml(path, "scenario")), ecu, f"{path}: ")
