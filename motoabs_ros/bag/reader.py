"""Reading rosbag2 MCAP bags back: raw CDR messages in the order written, checks, and recovery.

Every read verifies each chunk's CRC. A chunk that fails is skipped and counted, never
passed on; a file that ends before its footer (a killed logger) is read up to its last
complete record and reported *unfinished*. What was found is in a :class:`ScanReport`:
callers that need a whole bag (the bag-to-run reader) refuse anything less, the player
plays what is intact and says what it skipped, :func:`check` lists every problem, and
:func:`recover` rewrites an unfinished or damaged bag as a valid MCAP of its intact
chunks, keeping the original file beside it.
"""

from __future__ import annotations

import struct
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, cast

import yaml
from mcap.exceptions import McapError
from mcap.records import Channel, Chunk, Footer, Message, Schema
from mcap.stream_reader import StreamReader, breakup_chunk
from mcap.writer import CompressionType, Writer

from ..errors import BagError
from .writer import CHUNK_SIZE_BYTES, TopicInfo, build_metadata, write_metadata

#: What a torn or corrupt file raises while it is parsed.
_READ_ERRORS = (
    McapError,
    EOFError,
    ValueError,
    struct.error,
    KeyError,
    IndexError,
    UnicodeDecodeError,
    MemoryError,
    OverflowError,
)


@dataclass(frozen=True)
class RawMessage:
    """One message as stored: topic, type, CDR bytes and the log time, ns."""

    topic: str
    msgtype: str
    data: bytes
    log_time_ns: int
    publish_time_ns: int


@dataclass
class ScanReport:
    """What a read of one .mcap file found."""

    messages: int = 0
    chunks: int = 0
    #: chunk numbers (0-based) whose CRC failed, and the byte range of every chunk
    damaged_chunks: list[int] = field(default_factory=list)
    chunk_spans: list[tuple[int, int]] = field(default_factory=list)
    damaged_messages: int = 0  # message records found in damaged chunks, at least (not passed on)
    finished: bool = False  # the footer was reached: the writer finished the file
    stopped_at: int | None = None  # byte offset where a torn or corrupt record ended the read
    error: str = ""  # what ended it
    file_bytes: int = 0
    topics: dict[str, int] = field(default_factory=dict)  # readable messages a topic (check)

    @property
    def intact(self) -> bool:
        """Finished and no damaged chunk."""
        return self.finished and not self.damaged_chunks

    def problems(self) -> list[str]:
        """One line per problem (empty when intact)."""
        out = [
            f"chunk {n} (bytes {self.chunk_spans[n][0]}-{self.chunk_spans[n][1]}): CRC mismatch, "
            "its messages are damaged"
            for n in self.damaged_chunks
        ]
        if not self.finished:
            where = (
                f" at byte {self.stopped_at} of {self.file_bytes}"
                if self.stopped_at is not None
                else ""
            )
            out.append(
                f"unfinished: the file ends{where} before its footer "
                f"({self.error or 'no footer'}); "
                "was its logger killed? 'motoabs bag recover' rewrites it from its intact chunks"
            )
        return out


def mcap_path(bag: str | Path) -> Path:
    """The .mcap file of a bag folder."""
    bag = Path(bag)
    if not bag.exists():
        raise BagError(f"{bag}: no such bag folder; pass the folder the logger wrote")
    if not bag.is_dir():
        raise BagError(
            f"{bag}: not a folder; pass the bag folder (the one holding metadata.yaml and the "
            ".mcap)"
        )
    files = sorted(p for p in bag.glob("*.mcap") if p.is_file())
    if not files:
        raise BagError(f"{bag}: no .mcap file; pass a bag folder the logger wrote")
    return files[0]


class _Counting:
    """A read-only binary stream that knows how far it has been read."""

    def __init__(self, f: Any) -> None:
        self._f = f
        self.pos = 0

    def read(self, n: int = -1) -> bytes:
        data: bytes = self._f.read(n)
        self.pos += len(data)
        return data


def _count_messages(chunk: Chunk) -> int:
    """How many message records a chunk that failed its CRC seems to hold (as far as it parses)."""
    try:
        return sum(isinstance(r, Message) for r in breakup_chunk(chunk, validate_crc=False))
    except _READ_ERRORS:
        return 0


def scan(path: Path, report: ScanReport) -> Iterator[tuple[Schema, Channel, Message]]:
    """Every intact message of one .mcap file, with its schema and channel, in file order;
    ``report`` is filled as the read goes (complete once the iterator is exhausted)."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    report.file_bytes = path.stat().st_size
    with open(path, "rb") as raw:
        f = _Counting(raw)
        records = StreamReader(
            cast(IO[bytes], f),  # it only reads
            skip_magic=False,
            emit_chunks=True,
            validate_crcs=False,
            record_size_limit=64 * 2**20,
        ).records
        good = 0  # bytes up to the end of the last complete record (where the next one starts)
        while True:
            try:
                record = next(records)
            except StopIteration:
                if not report.finished:
                    report.stopped_at, report.error = good, "the file ends inside a record"
                return
            except _READ_ERRORS as exc:
                report.stopped_at, report.error = (
                    good,
                    f"{type(exc).__name__}: {exc}".splitlines()[0][:160],
                )
                return
            start, good = good, f.pos
            if isinstance(record, Chunk):
                report.chunk_spans.append((start, good))
                n = report.chunks
                report.chunks += 1
                try:
                    inner = breakup_chunk(record, validate_crc=True)
                except _READ_ERRORS:
                    report.damaged_chunks.append(n)
                    report.damaged_messages += _count_messages(record)
                    continue
            else:
                inner = [record]
            for r in inner:
                if isinstance(r, Schema):
                    schemas[r.id] = r
                elif isinstance(r, Channel):
                    channels[r.id] = r
                elif isinstance(r, Message):
                    ch = channels.get(r.channel_id)
                    sc = schemas.get(ch.schema_id) if ch is not None else None
                    if ch is None or sc is None:
                        continue
                    report.messages += 1
                    yield sc, ch, r
                elif isinstance(r, Footer):
                    report.finished = True


def read_messages(
    bag: str | Path, topics: set[str] | None = None, report: ScanReport | None = None
) -> Iterator[RawMessage]:
    """Every intact message of the bag (optionally only ``topics``), in the order written.

    Damaged chunks are skipped and an unfinished file is read to its last complete record;
    pass ``report`` to learn of either (it is complete once the iterator is exhausted)."""
    report = report if report is not None else ScanReport()
    for sc, ch, m in scan(mcap_path(bag), report):
        if topics is None or ch.topic in topics:
            yield RawMessage(ch.topic, sc.name, m.data, m.log_time, m.publish_time)


def read_metadata(bag: str | Path) -> dict[str, Any]:
    """The bag's ``rosbag2_bagfile_information``; a one-line BagError if missing or unreadable."""
    bag = Path(bag)
    if not bag.is_dir():
        raise BagError(f"{bag}: no such bag folder; pass the folder the logger wrote")
    path = bag / "metadata.yaml"
    fix = f"run 'motoabs bag recover {bag}' to rebuild it"
    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise BagError(f"{path}: missing; {fix}") from None
    except (UnicodeDecodeError, yaml.YAMLError):
        raise BagError(f"{path}: not a readable metadata file; {fix}") from None
    info = doc.get("rosbag2_bagfile_information") if isinstance(doc, dict) else None
    if (
        not isinstance(info, dict)
        or not isinstance(info.get("topics_with_message_count"), list)
        or not all(
            isinstance(t, dict)
            and isinstance(t.get("topic_metadata"), dict)
            and "name" in t["topic_metadata"]
            and "type" in t["topic_metadata"]
            for t in info["topics_with_message_count"]
        )
    ):
        raise BagError(
            f"{path}: not a rosbag2 metadata file (no rosbag2_bagfile_information with its "
            f"topics); {fix}"
        )
    return info


def _metadata_from(path: Path) -> dict[str, Any]:
    """metadata.yaml content for what the (finished) .mcap ``path`` holds."""
    counts: dict[tuple[str, str], int] = {}
    qos: dict[str, str] = {}
    first: int | None = None
    last = 0
    report = ScanReport()
    for sc, ch, m in scan(path, report):
        key = (ch.topic, sc.name)
        counts[key] = counts.get(key, 0) + 1
        qos.setdefault(ch.topic, ch.metadata.get("offered_qos_profiles", ""))
        first = m.log_time if first is None else min(first, m.log_time)
        last = max(last, m.log_time)
    topics = [
        TopicInfo(topic, msgtype, qos.get(topic, ""), 0, n)
        for (topic, msgtype), n in counts.items()
    ]
    return build_metadata(path.name, topics, first, last)


def other_readers(path: Path, expected: int) -> list[str]:
    """What two other readers make of the file: the mcap library's, through the file's summary
    and index as rosbag2's storage plugin reads it, and rosbags' (bag folder, metadata.yaml
    included). One line for each that fails or reads another number of messages than
    ``expected``; none when both read them all, so that a verdict here never contradicts
    another reader."""
    from mcap.reader import make_reader
    from rosbags.rosbag2 import Reader

    out = []
    try:
        with open(path, "rb") as f:
            n = sum(1 for _ in make_reader(f).iter_messages())
        if n != expected:
            out.append(
                f"the mcap library reads {n} messages through the file's index, not {expected}"
            )
    except Exception as exc:  # noqa: BLE001 - any failure of another reader is the finding
        out.append(f"the mcap library cannot read it ({type(exc).__name__}: {exc})")
    try:
        with Reader(path.parent) as reader:
            n = sum(1 for _ in reader.messages())
        if n != expected:
            out.append(f"rosbags reads {n} messages, not {expected}")
    except Exception as exc:  # noqa: BLE001
        out.append(f"rosbags cannot read it ({type(exc).__name__}: {exc})")
    return out


@dataclass(frozen=True)
class Recovery:
    """What :func:`recover` did."""

    kept: int  # messages in the rewritten file
    damaged_chunks: int  # chunks skipped for a CRC mismatch
    damaged_messages: int  # the messages found in them, at least
    dropped_bytes: int  # the torn tail that could not be read (0 if the file was finished)
    rewritten: bool  # False: the file was intact, only metadata.yaml was rebuilt
    original: Path | None  # where the original file was kept
    metadata: dict[str, Any]


def recover(bag: str | Path) -> Recovery:
    """Make a bag whose logger died (or whose file was damaged) readable again.

    An intact file only gets its ``metadata.yaml`` rebuilt. Otherwise every message of every
    intact chunk is written to a new, finished MCAP (summary and footer, by the mcap library)
    under the original name, the original kept beside it as ``<name>.damaged``, and
    ``metadata.yaml`` rebuilt from the new file."""
    path = mcap_path(bag)
    bag = path.parent
    report = ScanReport()
    messages = list(scan(path, report))
    if report.file_bytes == 0:
        raise BagError(
            f"{path}: the file is empty (its logger died before writing anything); nothing to "
            "recover"
        )
    if report.messages == 0 and report.stopped_at is not None and report.stopped_at <= 8:
        raise BagError(f"{path}: not an MCAP file ({report.error}); nothing to recover")
    if report.intact:
        meta = _metadata_from(path)
        write_metadata(bag, meta)
        if not other_readers(path, report.messages):  # intact to every reader, not only ours
            return Recovery(
                report.messages, 0, 0, 0, False, None, meta["rosbag2_bagfile_information"]
            )
    tmp = path.with_name(path.name + ".recovering")
    with open(tmp, "wb") as out:
        w = Writer(out, chunk_size=CHUNK_SIZE_BYTES, compression=CompressionType.NONE)
        w.start(profile="ros2", library="motoabs_ros recover")
        schema_ids: dict[int, int] = {}
        channel_ids: dict[int, int] = {}
        for sc, ch, m in messages:
            if sc.id not in schema_ids:
                schema_ids[sc.id] = w.register_schema(sc.name, sc.encoding, sc.data)
            if ch.id not in channel_ids:
                channel_ids[ch.id] = w.register_channel(
                    ch.topic, ch.message_encoding, schema_ids[sc.id], ch.metadata
                )
            w.add_message(channel_ids[ch.id], m.log_time, m.data, m.publish_time, m.sequence)
        w.finish()  # type: ignore[no-untyped-call]
    original = path.with_name(path.name + ".damaged")
    path.replace(original)
    tmp.replace(path)
    meta = _metadata_from(path)
    write_metadata(bag, meta)
    dropped = report.file_bytes - report.stopped_at if report.stopped_at is not None else 0
    return Recovery(
        report.messages,
        len(report.damaged_chunks),
        report.damaged_messages,
        dropped,
        True,
        original,
        meta["rosbag2_bagfile_information"],
    )


def check(bag: str | Path) -> tuple[ScanReport, list[str]]:
    """Verify a bag: every chunk's CRC, the footer, and metadata.yaml against the file.
    Returns the scan and one line per problem (none: the bag is sound)."""
    path = mcap_path(bag)
    report = ScanReport()
    counts: dict[str, int] = {}
    for _, ch, _ in scan(path, report):
        counts[ch.topic] = counts.get(ch.topic, 0) + 1
    report.topics = counts
    problems = report.problems()
    if report.messages == 0 and report.stopped_at is not None and report.stopped_at <= 8:
        return report, [f"{path.name}: not an MCAP file ({report.error})"]
    try:
        meta = read_metadata(path.parent)
    except BagError as exc:
        return report, [*problems, str(exc)]
    listed = {
        t["topic_metadata"]["name"]: t.get("message_count")
        for t in meta["topics_with_message_count"]
    }
    for topic in sorted(set(listed) | set(counts)):
        if listed.get(topic) != counts.get(topic, 0):
            problems.append(
                f"{topic}: metadata.yaml says {listed.get(topic, 'nothing')}, "
                f"the file holds {counts.get(topic, 0)} readable messages"
            )
    if meta.get("relative_file_paths") not in (None, [path.name]):
        problems.append(
            f"metadata.yaml lists {meta.get('relative_file_paths')}, the folder holds {path.name}"
        )
    if not problems:  # sound to this scan: sound to the other readers too, or said
        problems += other_readers(path, report.messages)
    return report, problems
