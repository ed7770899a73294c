"""Reading rosbag2 MCAP bags back: raw CDR messages in log-time order, and recovery.

Works on finished bags and on bags cut off mid-write (a killed logger): the
MCAP records are read in file order up to the last complete one.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import yaml
from mcap.exceptions import McapError
from mcap.stream_reader import StreamReader
from mcap.records import Channel, Message, Schema

from ..errors import BagError
from .writer import TopicInfo, build_metadata, write_metadata


@dataclass(frozen=True)
class RawMessage:
    """One message as stored: topic, type, CDR bytes and the log time, ns."""

    topic: str
    msgtype: str
    data: bytes
    log_time_ns: int
    publish_time_ns: int


def mcap_path(bag: str | Path) -> Path:
    """The .mcap file of a bag folder (or the file itself)."""
    bag = Path(bag)
    if bag.is_file():
        return bag
    files = sorted(bag.glob("*.mcap"))
    if not files:
        raise BagError(f"{bag}: no .mcap file; pass a bag folder the logger wrote")
    return files[0]


def read_messages(bag: str | Path, topics: set[str] | None = None) -> Iterator[RawMessage]:
    """Every message of the bag (optionally only ``topics``), in the order written."""
    path = mcap_path(bag)
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f, skip_magic=False, emit_chunks=False).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Message):
                    ch = channels[record.channel_id]
                    if topics is None or ch.topic in topics:
                        yield RawMessage(ch.topic, schemas[ch.schema_id].name, record.data,
                                         record.log_time, record.publish_time)
        except (McapError, EOFError, ValueError, struct.error):
            return  # a cut-off file: everything up to the last complete record has been read


def read_metadata(bag: str | Path) -> dict:
    """The bag's ``rosbag2_bagfile_information``."""
    if not Path(bag).is_dir():
        raise BagError(f"{bag}: no such bag folder; pass the folder the logger wrote")
    path = Path(bag) / "metadata.yaml"
    try:
        return yaml.safe_load(path.read_text())["rosbag2_bagfile_information"]
    except FileNotFoundError:
        raise BagError(f"{path}: missing; run 'motoabs bag recover {bag}' to rebuild it") from None


def recover(bag: str | Path) -> dict:
    """Rebuild ``metadata.yaml`` of a bag whose logger died, from the messages that reached the file."""
    bag = Path(bag)
    path = mcap_path(bag)
    counts: dict[tuple[str, str], int] = {}
    qos: dict[str, str] = {}
    first: int | None = None
    last = 0
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f, skip_magic=False, emit_chunks=False).records:
                if isinstance(record, Channel):
                    qos[record.topic] = record.metadata.get("offered_qos_profiles", "")
        except (McapError, EOFError, ValueError, struct.error):
            pass
    for m in read_messages(bag):
        counts[(m.topic, m.msgtype)] = counts.get((m.topic, m.msgtype), 0) + 1
        first = m.log_time_ns if first is None else min(first, m.log_time_ns)
        last = max(last, m.log_time_ns)
    topics = [TopicInfo(topic, msgtype, qos.get(topic, ""), 0, n) for (topic, msgtype), n in counts.items()]
    meta = build_metadata(path.name, topics, first, last)
    write_metadata(bag, meta)
    return meta["rosbag2_bagfile_information"]
