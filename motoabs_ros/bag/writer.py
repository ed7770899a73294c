"""rosbag2 bag writer: a folder with ``metadata.yaml`` and one ``.mcap`` file.

The writer stores the serialized CDR it is handed, never re-encoding it. It is a
context manager: leaving the ``with`` block (normally or by an exception) writes
the MCAP summary and ``metadata.yaml``, so a bag is always finished. Every
``flush_interval_s`` (wall time) the chunk in progress is closed and handed to the
operating system, so a writer killed outright loses at most that much; a bag cut
off so is rewritten from its intact chunks by :func:`motoabs_ros.bag.reader.recover`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import IO, Any

import yaml
from mcap.writer import CompressionType, Writer

from ..errors import BagError
from .msgdefs import full_definition, type_hash

#: The rosbag2 metadata version Jazzy writes.
METADATA_VERSION = 8
ROS_DISTRO = "jazzy"
#: Chunk size: small enough that a crash loses little, large enough to keep writing cheap.
CHUNK_SIZE_BYTES = 256 * 1024
#: Longest wall time between two flushes: what a killed writer can lose at most.
FLUSH_INTERVAL_S = 0.5


@dataclass
class TopicInfo:
    """One recorded topic: name, type, the QoS its publishers offered (rosbag2 YAML) and a
    count."""

    name: str
    msgtype: str
    qos_yaml: str
    channel_id: int
    count: int = 0


def qos_yaml(profiles: list[dict[str, Any]]) -> str:
    """rosbag2's ``offered_qos_profiles`` string for a list of QoS dicts."""
    return yaml.safe_dump(profiles, sort_keys=False) if profiles else ""


class BagWriter:
    """Write one rosbag2 MCAP bag; use as ``with BagWriter(path) as bag: ...``."""

    def __init__(self, path: str | Path, flush_interval_s: float = FLUSH_INTERVAL_S) -> None:
        self.path = Path(path)
        self.flush_interval_s = flush_interval_s
        if self.path.exists() and any(self.path.iterdir()):
            raise BagError(
                f"bag folder {self.path} exists and is not empty; pick a new --bag folder"
            )
        self.path.mkdir(parents=True, exist_ok=True)
        self.mcap_name = f"{self.path.name}_0.mcap"
        self._file: IO[bytes] = open(self.path / self.mcap_name, "wb")  # noqa: SIM115 - closed in close()
        self._writer = Writer(
            self._file, chunk_size=CHUNK_SIZE_BYTES, compression=CompressionType.NONE
        )
        self._writer.start(profile="ros2", library="motoabs_ros")
        self.topics: dict[str, TopicInfo] = {}
        self._schemas: dict[str, int] = {}
        self._first_ns: int | None = None
        self._last_ns = 0
        self._flushed = time.monotonic()
        self.closed = False

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def add_topic(
        self, name: str, msgtype: str, qos_profiles: list[dict[str, Any]] | None = None
    ) -> TopicInfo:
        """Register a topic (once); its schema is the full ros2msg definition of ``msgtype``."""
        if name in self.topics:
            return self.topics[name]
        if msgtype not in self._schemas:
            self._schemas[msgtype] = self._writer.register_schema(
                name=msgtype, encoding="ros2msg", data=full_definition(msgtype).encode()
            )
        text = qos_yaml(qos_profiles or [])
        channel = self._writer.register_channel(
            topic=name,
            message_encoding="cdr",
            schema_id=self._schemas[msgtype],
            metadata={"offered_qos_profiles": text},
        )
        info = TopicInfo(name, msgtype, text, channel)
        self.topics[name] = info
        return info

    def write(
        self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int | None = None
    ) -> None:
        """Append one serialized message of a registered topic."""
        info = self.topics.get(topic)
        if info is None:
            raise BagError(
                f"topic {topic} is not registered in bag {self.path}; call add_topic first"
            )
        self._writer.add_message(
            channel_id=info.channel_id,
            log_time=log_time_ns,
            data=data,
            publish_time=log_time_ns if publish_time_ns is None else publish_time_ns,
            sequence=info.count,
        )
        info.count += 1
        if self._first_ns is None or log_time_ns < self._first_ns:
            self._first_ns = log_time_ns
        self._last_ns = max(self._last_ns, log_time_ns)
        now = time.monotonic()
        if now - self._flushed >= self.flush_interval_s:
            self.flush(now)

    def flush(self, now: float | None = None) -> None:
        """Close the chunk in progress and hand everything written to the operating system."""
        self._writer.flush()  # type: ignore[no-untyped-call]
        self._flushed = time.monotonic() if now is None else now

    @property
    def message_count(self) -> int:
        """Messages written so far."""
        return sum(t.count for t in self.topics.values())

    def metadata(self) -> dict[str, Any]:
        """The rosbag2 ``metadata.yaml`` content for what has been written."""
        return build_metadata(
            self.mcap_name, list(self.topics.values()), self._first_ns, self._last_ns
        )

    def close(self) -> None:
        """Finish the MCAP file and write ``metadata.yaml`` (idempotent)."""
        if self.closed:
            return
        self.closed = True
        try:
            self._writer.finish()  # type: ignore[no-untyped-call]
        finally:
            self._file.close()
            write_metadata(self.path, self.metadata())


def build_metadata(
    mcap_name: str, topics: list[TopicInfo], first_ns: int | None, last_ns: int
) -> dict[str, Any]:
    """rosbag2 ``metadata.yaml`` content (version 8) for one MCAP file."""
    start = first_ns or 0
    duration = last_ns - start if first_ns is not None else 0
    total = sum(t.count for t in topics)
    entries = [
        {
            "topic_metadata": {
                "name": t.name,
                "type": t.msgtype,
                "serialization_format": "cdr",
                "offered_qos_profiles": t.qos_yaml,
                "type_description_hash": type_hash(t.msgtype),
            },
            "message_count": t.count,
        }
        for t in topics
    ]
    return {
        "rosbag2_bagfile_information": {
            "version": METADATA_VERSION,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": total,
            "topics_with_message_count": entries,
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [mcap_name],
            "files": [
                {
                    "path": mcap_name,
                    "starting_time": {"nanoseconds_since_epoch": start},
                    "duration": {"nanoseconds": duration},
                    "message_count": total,
                }
            ],
            "custom_data": {},
            "ros_distro": ROS_DISTRO,
        }
    }


def write_metadata(path: Path, metadata: dict[str, Any]) -> None:
    """Write ``metadata.yaml`` atomically (a crash never leaves half a file)."""
    tmp = path / "metadata.yaml.tmp"
    tmp.write_text(yaml.safe_dump(metadata, sort_keys=False))
    tmp.replace(path / "metadata.yaml")
