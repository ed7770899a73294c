"""Complete ``ros2msg`` message definitions (a type's .msg text plus every nested type's).

rosbag2 stores these as MCAP schemas so that tools without the message packages
(Foxglove, the rosbags library) can decode the bag. The .msg files come from the
installed message packages: every prefix on ``AMENT_PREFIX_PATH``, this Python's
prefix (the PyPI wheels put ``share/<pkg>/msg`` there) and ``/opt/ros/jazzy``.
"""

from __future__ import annotations

import json
import os
import re
import sys
from functools import cache
from pathlib import Path

from ..errors import BagError

PRIMITIVES = {
    "bool",
    "byte",
    "char",
    "float32",
    "float64",
    "int8",
    "uint8",
    "int16",
    "uint16",
    "int32",
    "uint32",
    "int64",
    "uint64",
    "string",
    "wstring",
}
DELIMITER = "=" * 80


def _prefixes() -> list[Path]:
    """Install prefixes to search for message packages, in order."""
    paths = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    paths += [Path(sys.prefix), Path("/opt/ros/jazzy")]
    return paths


@cache
def msg_text(msgtype: str) -> str:
    """The .msg text of ``pkg/msg/Name``; BagError if no installed package has it."""
    return _share_file(msgtype, ".msg").read_text()


def _field_types(text: str, pkg: str) -> list[str]:
    """Non-primitive field types of one .msg text, as ``pkg/msg/Name`` (constants skipped)."""
    out = []
    for raw in text.splitlines():
        words = raw.split("#", 1)[0].split()
        if len(words) < 2 or "=" in words[1] or words[0].startswith("="):
            continue  # blank, comment or a constant (TYPE NAME=VALUE)
        base = re.split(r"[\[<]", words[0], maxsplit=1)[0]
        if base in PRIMITIVES:
            continue
        dep_pkg, _, name = base.rpartition("/")
        out.append(f"{dep_pkg or pkg}/msg/{name}")
    return out


def _share_file(msgtype: str, suffix: str) -> Path:
    """Path of ``share/<pkg>/msg/<Name><suffix>`` in the first prefix that has it."""
    pkg, _, name = msgtype.split("/")
    for prefix in _prefixes():
        path = prefix / "share" / pkg / "msg" / f"{name}{suffix}"
        if path.is_file():
            return path
    raise BagError(
        f"message definition {msgtype} not found under {', '.join(map(str, _prefixes()))}; "
        "install the message package or set AMENT_PREFIX_PATH"
    )


@cache
def type_hash(msgtype: str) -> str:
    """The RIHS01 type-description hash rosbag2 records per topic ('' if the package ships
    none)."""
    try:
        doc = json.loads(_share_file(msgtype, ".json").read_text())
    except BagError:
        return ""
    for entry in doc.get("type_hashes", []):
        if entry.get("type_name") == msgtype:
            return str(entry.get("hash_string", ""))
    return ""


@cache
def full_definition(msgtype: str) -> str:
    """The complete ros2msg definition of ``msgtype`` (top-level first, each dependency once)."""
    seen: list[str] = []

    def visit(t: str) -> None:
        for dep in _field_types(msg_text(t), t.split("/")[0]):
            if dep not in seen and dep != msgtype:
                seen.append(dep)
                visit(dep)

    visit(msgtype)
    parts = [msg_text(msgtype).rstrip("\n")]
    for dep in seen:
        parts.append(f"{DELIMITER}\nMSG: {dep}\n{msg_text(dep).rstrip(chr(10))}")
    return "\n".join(parts) + "\n"
