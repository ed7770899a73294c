"""Bad input, everywhere a user can give it: one line naming the problem, exit 2, nothing started.

A corpus of command lines and of parameter files broken one field at a time (made from the
shipped files, so every parameter is covered), then property-based fuzzing of both with
Hypothesis. Every case is run through ``motoabs``'s own ``main`` and must end with status 2
and exactly one line on stderr holding the expected words, no traceback.
"""

from __future__ import annotations

import copy
import functools
import math
import re
import tempfile
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from motoabs_ros import cli
from motoabs_ros.config import config_dir, flatten, lookup_spec
from motoabs_ros.ecu.ecu import ECU_FILE_LAYOUT
from motoabs_ros.errors import ConfigError
from motoabs_ros.model.plant import PLANT_FILE_LAYOUT, load_plant_config

CLI_CORPUS: list[tuple[list[str], str]] = [
    # scenario options, on the three commands that take them
    *[
        (c + a, w)
        for c in (["simulate"], ["run"], ["plot", "--out", "/tmp/motoabs-corpus"])
        for a, w in [
            (["--surface", "ice"], "surface: unknown value 'ice'; accepted: asphalt, slippery"),
            (["--surface", ""], "surface: unknown value ''"),
            (["--lever", "max"], "lever: unknown value 'max'; accepted:"),
            (["--lever", ""], "lever: unknown value ''"),
            (
                ["--controller", "pid"],
                "controller: unknown value 'pid'; accepted: smc_pwm, p1r4, none, off",
            ),
            (["--controller", ""], "controller: unknown value ''"),
            (["--v0-kmh", "-5"], "v0_kmh: -5.0 is out of range"),
            (["--v0-kmh", "300"], "v0_kmh: 300.0 is out of range; accepted 0.0 to 144.0"),
            (["--v0-kmh", "nan"], "v0_kmh: expected a finite number"),
            (["--v0-kmh", "inf"], "v0_kmh: expected a finite number"),
            (["--v0-kmh", "fast"], "argument --v0-kmh: invalid float value"),
            (["--seed", "-1"], "seed: -1 is out of range"),
            (["--seed", "1.5"], "argument --seed: invalid int value"),
            (["--seed", str(2**40)], "seed:"),
            (["--fault", "wheel:zero@0.3"], "unknown target 'wheel'"),
            (["--fault", "accel:melt@0.3"], "unknown kind 'melt' for accel"),
            (["--fault", "accel:zero"], "malformed"),
            (["--fault", "accel:zero@"], "malformed"),
            (["--fault", "accel:zero@-1"], "must be a finite number of seconds >= 0"),
            (["--fault", "accel:zero@nan"], "must be a finite number of seconds >= 0"),
            (["--fault", "accel:zero@99"], "outside the run"),
            (["--fault", "accel:offset@1"], "offset needs a number"),
            (["--fault", "accel:gain:x@1"], "argument 'x' is not a number"),
            (["--fault", "accel:noise:-2@1"], "must be a finite number >= 0"),
            (["--fault", "accel:nan:3@1"], "nan takes no argument"),
            (["--fault", "modulator:zero@1"], "accepted: motor_open, motor_stuck"),
            (["--fault", "accel:zero@1", "--fault", "accel:nan@2"], "already has a fault"),
            (["--fault", ""], "malformed"),
            (["--road", ""], "--road: empty; give segments such as asphalt:8,slippery"),
            (["--road", "  "], "--road: empty"),
            (["--bogus"], "unrecognized arguments: --bogus"),
        ]
    ],
    # run
    (["run", "--bag", ""], "--bag: empty"),
    (["run", "--bag", "/etc/hostname"], "--bag: '/etc/hostname' exists and is not a folder"),
    (["run", "--bag", "/proc/x"], "--bag: cannot create '/proc/x'"),
    (["run", "--bag", "/proc/x/y"], "--bag: cannot create"),
    (["run", "--domain-id", "-1"], "--domain-id: -1 is out of range; accepted 0 to 232"),
    (["run", "--domain-id", "233"], "--domain-id: 233 is out of range"),
    (["run", "--domain-id", "x"], "argument --domain-id: invalid int value"),
    (["run", "--timeout", "nan"], "--timeout: nan is not a positive number"),
    (["run", "--timeout", "inf"], "--timeout: inf is not a positive number"),
    (["run", "--timeout", "0"], "--timeout: 0.0 is not a positive number"),
    (["run", "--timeout", "-3"], "--timeout: -3.0 is not a positive number"),
    (["run", "--clock", "wall"], "argument --clock: invalid choice: 'wall'"),
    (["run", "--bag", "/tmp/" + "b" * 300], "is 300 bytes (305 for the .logs beside it); this"),
    (["run", "--bag", "/tmp/" + "b" * 252], "is 252 bytes (257 for the .logs beside it)"),
    (["run", "--bag", "/tmp/" + "d" * 300 + "/bag"], "is 300 bytes"),
    (["run", "--namespace", "/" + "n" * 300], "--namespace: 301 characters is too long"),
    (["run", "--namespace", "n" * 230], "--namespace: 231 characters is too long"),
    # simulate, plot
    (["simulate", "--plot", "/tmp"], "--plot: '/tmp' is a folder or empty"),
    (["simulate", "--plot", ""], "--plot: '' is a folder or empty"),
    (["simulate", "--plot", "/proc/x/a.png"], "--plot: cannot write '/proc/x/a.png'"),
    (["simulate", "--plot", "/tmp/a.jpg"], "does not end in .png"),
    (["plot", "--out", "/proc/x"], "--out: cannot create '/proc/x'"),
    (["plot", "--out", "/etc/hostname"], "--out: '/etc/hostname' exists and is not a folder"),
    (["plot", "--out", ""], "--out: empty"),
    # bag, faults, paper, top level
    (["bag", "recover", "/etc/hostname"], "not a folder (pass the bag folder, not a file in it)"),
    (["bag", "check", "/etc/hostname"], "not a folder"),
    (["bag", "recover", "/nowhere/at/all"], "no such folder"),
    (["bag", "check", "/nowhere/at/all"], "no such folder"),
    (["bag", "fix", "/tmp"], "argument action: invalid choice: 'fix'"),
    (["bag"], "the following arguments are required"),
    (
        ["faults", "--surface", "ice"],
        "--surface: unknown value 'ice'; accepted: asphalt, slippery",
    ),
    (["faults", "--seeds", "x"], "argument --seeds: invalid int value"),
    (["faults", "--seeds", "0"], "--seeds: 0 is out of range; give 1 to 1000"),
    (["faults", "--seeds", "1000000000"], "--seeds: 1000000000 is out of range"),
    (["paper", "--seeds", "0"], "--seeds: 0 is out of range; give 1 to 1000"),
    (["plot", "--out", "/tmp/" + "p" * 300], "--out: the name"),
    (["paper", "--rows", "3"], "unrecognized arguments: --rows"),
    ([], "the following arguments are required: command"),
    (["frobnicate"], "argument command: invalid choice: 'frobnicate'"),
    (["--plant-config", "/nowhere.yaml", "simulate"], "no such parameter file"),
    (["--plant-config", "/tmp", "simulate"], "/tmp: is a folder; pass a parameter file"),
    (["--ecu-config", "/tmp", "simulate"], "/tmp: is a folder; pass a parameter file"),
    (
        ["--plant-config", "/etc/hostname", "simulate"],
        "expected 'plant_node: ros__parameters: ...' at the top",
    ),
    (
        ["--ecu-config", "/etc/hostname", "simulate"],
        "expected 'ecu_node: ros__parameters: ...' at the top",
    ),
]


def run_main(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    """Exit status and stderr of ``motoabs ARGV``, in this process."""
    try:
        status = cli.main(argv)
    except SystemExit as exc:  # argparse
        status = int(exc.code or 0)
    return status, capsys.readouterr().err


def assert_one_line(status: int, err: str, words: str) -> None:
    lines = err.strip().splitlines()
    assert status == 2, err
    assert len(lines) == 1 and "Traceback" not in err, err
    assert words in lines[0], f"{words!r} not in {lines[0]!r}"


@pytest.mark.parametrize(
    "argv,words", CLI_CORPUS, ids=[" ".join(a) or "(none)" for a, _ in CLI_CORPUS]
)
def test_a_bad_command_line_is_one_line_and_exit_2(
    argv: list[str],
    words: str,
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.chdir(tmp_path)  # a run refused late would leave bags/ here, not in the repository
    assert_one_line(*run_main(argv, capsys), words)
    assert not (tmp_path / "bags").exists()  # nothing started


_DELETE = object()


def _dump(d: dict) -> str:
    """YAML text of ``d``, by libyaml's emitter where PyYAML has it (the corpus writes over a
    thousand files at import: the pure-Python emitter took 20 s of every collection)."""
    return yaml.dump(d, Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper))


@functools.cache
def _parsed(text: str) -> dict:
    """A shipped parameter file's text, parsed once (the corpus edits copies of it)."""
    return dict(yaml.safe_load(text))


def _edited(text: str, node: str, key: str, value: Any = _DELETE) -> dict:
    """The parameter file ``text`` with ``key`` set to ``value`` (or removed)."""
    d = copy.deepcopy(_parsed(text))
    sect = d[node]["ros__parameters"]
    *path, leaf = key.split(".")
    for p in path:
        sect = sect[p]
    if value is _DELETE:
        del sect[leaf]
    else:
        sect[leaf] = value
    return d


def _file_cases(node: str, name: str, layout: Any) -> list[tuple[str, str, str]]:
    """(case id, file text, expected words): the shipped file broken one way at a time."""
    text = (config_dir() / name).read_text()
    doc = yaml.safe_load(text)
    flat = flatten(doc[node]["ros__parameters"])
    cases = []

    for key, value in flat.items():
        spec = lookup_spec(key, layout)
        if spec is None:
            continue
        typ, meta = spec
        cases.append((f"{name} {key} missing", _dump(_edited(text, node, key)), f"{key}: missing"))
        wrong: Any = "fast" if typ is not str else 3
        cases.append(
            (
                f"{name} {key} wrong type",
                _dump(_edited(text, node, key, wrong)),
                f"{key}: expected",
            )
        )
        if meta.get("hi") is not None and typ in (int, float):
            big = typ(meta["hi"]) * 2 + 1
            cases.append(
                (
                    f"{name} {key} too big",
                    _dump(_edited(text, node, key, big)),
                    f"{key}: {big!r} is out of range",
                )
            )
        leaf = key.rsplit(".", 1)[-1]
        typo = key[: -len(leaf)] + leaf + "x"
        d = _edited(text, node, typo, value)
        cases.append(
            (
                f"{name} {key} typo",
                _dump(d),
                f"{typo}: unknown parameter; did you mean {key!r}?",
            )
        )
    cases += [
        (f"{name} duplicate key", text + f"\n{node}:\n  ros__parameters: {{}}\n", "duplicate key"),
        (f"{name} empty", "", "at the top"),
        (f"{name} a list", "- 1\n- 2\n", "at the top"),
        (
            f"{name} no section",
            "other_node:\n  ros__parameters: {}\n",
            f"no '{node.rsplit('/', 1)[-1]}: ros__parameters:' section",
        ),
        (f"{name} bad yaml", f"{node}:\n  ros__parameters: [unclosed\n", "line"),
        (f"{name} tab", f"{node}:\n\tros__parameters: 1\n", "line"),
        # YAML that PyYAML reads one way and ROS 2's parameter parser (rcl) another
        (
            f"{name} complex key",
            f"{node}:\n  ros__parameters:\n    ? [a, b]\n    : 1\n",
            "a key that is not a name (a list or mapping); write a name",
        ),
        (
            f"{name} alias",
            text.replace("ros__parameters:", "ros__parameters: &all", 1),
            "an anchor or alias ('&name', '*name'), which ROS 2's parameter parser does not read",
        ),
        (
            f"{name} alias bomb",
            f"{node}:\n  ros__parameters:\n    a: &a [x, x, x, x, x, x, x, x, x]\n"
            + "".join(
                f"    {c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n"
                for p, c in zip("abcdefgh", "bcdefghi")
            )
            + "    z: *i\n",
            "an anchor or alias",
        ),  # fmt: skip
        (
            f"{name} two spellings",
            _dump(_two_spellings(_parsed(text), node)),
            "given twice (once dotted, once nested); keep one",
        ),
    ]
    return cases


def _two_spellings(doc: dict, node: str) -> dict:
    """``doc`` with its first nested parameter also given dotted beside its section."""
    d = copy.deepcopy(doc)
    params = d[node]["ros__parameters"]
    section = next(k for k, v in params.items() if isinstance(v, dict))
    leaf = next(iter(params[section]))
    params[f"{section}.{leaf}"] = params[section][leaf]
    return d


FILE_CORPUS = [
    ("plant", *c) for c in _file_cases("/**/plant_node", "plant.yaml", PLANT_FILE_LAYOUT)
] + [("ecu", *c) for c in _file_cases("/**/ecu_node", "ecu.yaml", ECU_FILE_LAYOUT)]


@pytest.mark.slow  # conftest: not in the quick tier
@pytest.mark.parametrize("which,case,text,words", FILE_CORPUS, ids=[c[1] for c in FILE_CORPUS])
def test_a_broken_parameter_file_is_one_line_and_exit_2(
    which: str,
    case: str,
    text: str,
    words: str,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    f = tmp_path / f"{which}.yaml"
    f.write_text(text)
    assert_one_line(*run_main([f"--{which}-config", str(f), "simulate"], capsys), words)


def test_a_parameter_file_that_is_not_utf8_or_has_a_repeated_key_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "p.yaml"
    f.write_bytes(
        (config_dir() / "plant.yaml")
        .read_bytes()
        .replace(b"# Plant node", b"# Plant \xff\xfe node")
    )
    assert_one_line(*run_main(["--plant-config", str(f), "simulate"], capsys), "not UTF-8 text")
    text = (config_dir() / "plant.yaml").read_text()
    f.write_text(
        text.replace("      mass_kg: 160.0", "      mass_kg: 160.0\n      mass_kg: 170.0")
    )
    assert_one_line(
        *run_main(["--plant-config", str(f), "simulate"], capsys), "duplicate key 'mass_kg'"
    )


@pytest.mark.parametrize(
    ("old", "new", "words"),
    [
        ("mass_kg: 160.0", "mass_kg: 1_60.0", "bike.mass_kg: expected a double, got str '1_60.0'"),
        ("v0_kmh: 65.0", "v0_kmh: 1:05", "scenario.v0_kmh: expected a double, got str '1:05'"),
        ("seed: 1 ", "seed: 0o17 ", "scenario.seed: expected an integer, got str '0o17'"),
        ("mass_kg: 160.0", "mass_kg: 1.6e2", None),  # rcl's doubles are doubles here too
        ("mass_kg: 160.0", "mass_kg: 16e1", None),
    ],
)
def test_numbers_are_typed_as_ros_2_types_them(
    old: str, new: str, words: str | None, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """YAML 1.1 reads ``1_60.0`` as 160.0 and ``1:05`` as 65 (base 60); rcl, which the nodes
    read their files with, takes both as text, and so does every command here: what
    ``simulate`` accepts, the graph accepts."""
    from motoabs_ros.model.plant import load_plant_config

    text = (config_dir() / "plant.yaml").read_text()
    assert old in text
    f = tmp_path / "p.yaml"
    f.write_text(text.replace(old, new, 1))
    if words is None:
        assert load_plant_config(f).params.bike.mass_kg == 160.0
    else:
        assert_one_line(*run_main(["--plant-config", str(f), "simulate"], capsys), words)


def test_only_a_regular_file_of_sane_size_is_read(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A device (endless), a pipe (blocks) or a huge file is refused before it is read."""
    import os

    fifo = tmp_path / "fifo.yaml"
    os.mkfifo(fifo)
    big = tmp_path / "big.yaml"
    big.write_text((config_dir() / "plant.yaml").read_text() + "#" * (2 << 20))
    for path, words in [
        ("/dev/zero", "/dev/zero: not a regular file (a device, pipe or socket)"),
        (str(fifo), "fifo.yaml: not a regular file"),
        (str(big), "a parameter file is a few KB (1 MiB at most)"),
    ]:
        assert_one_line(*run_main(["--plant-config", path, "simulate"], capsys), words)


def test_the_corpus_is_large_and_counted() -> None:
    n = len(CLI_CORPUS) + len(FILE_CORPUS) + 2
    print(
        f"bad-input corpus: {len(CLI_CORPUS)} command lines, {len(FILE_CORPUS) + 2} parameter "
        f"files, {n} in all"
    )
    assert n >= 150


# --- property-based: whatever is typed, a result or one line with exit 2 ------------------------

NAMES = st.one_of(
    st.sampled_from(["asphalt", "slippery", "moderate", "low", "smc_pwm", "off", "p1r4"]),
    st.text(
        alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"),
        max_size=12,
    ),
)
FAULTS = st.one_of(
    st.text(max_size=30).filter(lambda s: "\x00" not in s),
    st.builds(
        lambda t, k, a, at: f"{t}:{k}{a}@{at}",
        st.sampled_from(["front_wheel", "accel", "modulator", "rear", ""]),
        st.sampled_from(["zero", "offset", "nan", "motor_open", "spike", "x"]),
        st.sampled_from(["", ":1.5", ":-3", ":nan", ":a"]),
        st.sampled_from(["0.3", "-1", "nan", "1e9", "x", ""]),
    ),
)


@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    surface=NAMES,
    lever=NAMES,
    controller=NAMES,
    v0=st.one_of(st.floats(allow_nan=True), st.just(60.0)),
    fault=st.one_of(st.none(), FAULTS),
)
def test_fuzzed_command_lines_run_or_refuse_in_one_line(
    surface: str,
    lever: str,
    controller: str,
    v0: float,
    fault: str | None,
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = [
        "simulate",
        "--surface",
        surface,
        "--lever",
        lever,
        "--controller",
        controller,
        "--v0-kmh",
        repr(v0),
        "--json",
    ]
    if fault is not None:
        argv += ["--fault", fault]
    status, err = run_main(argv, capsys)
    assert status in (0, 2, 3), err
    assert "Traceback" not in err
    if status == 2:
        assert len(err.strip().splitlines()) == 1, err


SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True),
    st.text(max_size=8),
    st.lists(st.integers(), max_size=3),
)


@pytest.mark.slow  # conftest: not in the quick tier
@settings(max_examples=60, deadline=None)
@given(index=st.integers(0, 10**6), value=SCALARS)
def test_fuzzed_parameter_files_load_or_raise_one_config_error(index: int, value: Any) -> None:
    text = (config_dir() / "plant.yaml").read_text()
    flat = flatten(yaml.safe_load(text)["/**/plant_node"]["ros__parameters"])
    key = list(flat)[index % len(flat)]
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "plant.yaml"
        f.write_text(_dump(_edited(text, "/**/plant_node", key, value)))
        try:
            load_plant_config(f)
        except ConfigError as exc:
            error: str | None = str(exc)
        else:
            error = None
    if error is not None:
        assert "\n" not in error and re.search(r"\w", error)
    else:  # accepted: then the value was of the right type and in range
        assert not (isinstance(value, float) and not math.isfinite(value))
