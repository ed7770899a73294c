"""Bag I/O without a running graph: definitions, writing, reading back with rosbags, recovery."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from motoabs_ros.bag.msgdefs import _field_types, full_definition, type_hash
from motoabs_ros.bag.reader import ScanReport, check, read_messages, read_metadata, recover
from motoabs_ros.bag.writer import BagWriter
from motoabs_ros.errors import BagError

QOS = [
    {
        "history": 1,
        "depth": 1000,
        "reliability": 1,
        "durability": 2,
        "deadline": {"sec": 0, "nsec": 0},
        "lifespan": {"sec": 0, "nsec": 0},
        "liveliness": 1,
        "liveliness_lease_duration": {"sec": 0, "nsec": 0},
        "avoid_ros_namespace_conventions": False,
    }
]
TYPES = get_typestore(Stores.ROS2_JAZZY)


def joint_state_cdr(i: int) -> bytes:
    """A JointState serialised by rosbags' own encoder (independent of rclpy)."""
    js = TYPES.types["sensor_msgs/msg/JointState"]
    hdr = TYPES.types["std_msgs/msg/Header"](
        stamp=TYPES.types["builtin_interfaces/msg/Time"](sec=i, nanosec=5), frame_id="base_link"
    )
    import numpy as np

    msg = js(
        header=hdr,
        name=["front_wheel", "rear_wheel"],
        position=np.array([], dtype=float),
        velocity=np.array([float(i), 2.0 * i]),
        effort=np.array([], dtype=float),
    )
    return bytes(TYPES.serialize_cdr(msg, "sensor_msgs/msg/JointState"))


def test_field_types_skip_constants_and_primitives():
    text = (
        "uint8 OK=0\nstring NAME = x\nstd_msgs/Header header\nKeyValue[] values\n"
        "float64[9] cov\nstring<=5 s\n"
    )
    assert _field_types(text, "diagnostic_msgs") == [
        "std_msgs/msg/Header",
        "diagnostic_msgs/msg/KeyValue",
    ]


def test_full_definition_holds_every_nested_type_once():
    text = full_definition("nav_msgs/msg/Odometry")
    deps = [ln[5:] for ln in text.splitlines() if ln.startswith("MSG: ")]
    assert len(deps) == len(set(deps))
    for t in (
        "std_msgs/msg/Header",
        "builtin_interfaces/msg/Time",
        "geometry_msgs/msg/PoseWithCovariance",
        "geometry_msgs/msg/Vector3",
        "geometry_msgs/msg/Quaternion",
    ):
        assert t in deps
    assert type_hash("nav_msgs/msg/Odometry").startswith("RIHS01_")
    with pytest.raises(BagError, match="not found"):
        full_definition("no_such_pkg/msg/Nothing")


def test_written_bag_reads_back_with_rosbags(tmp_path: Path):
    bag = tmp_path / "bag"
    with BagWriter(bag) as w:
        w.add_topic("/bike/wheel_speeds", "sensor_msgs/msg/JointState", QOS)
        for i in range(20):
            w.write("/bike/wheel_speeds", joint_state_cdr(i), 1_000 + i * 10_000_000)
    meta = read_metadata(bag)
    assert meta["message_count"] == 20 and meta["storage_identifier"] == "mcap"
    assert (
        meta["topics_with_message_count"][0]["topic_metadata"]["type"]
        == "sensor_msgs/msg/JointState"
    )
    with AnyReader([bag]) as reader:
        got = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages()]
    assert [m.velocity[0] for m in got] == [float(i) for i in range(20)]
    assert [m.header.stamp.sec for m in got] == list(range(20))
    assert [m.data for m in read_messages(bag)] == [joint_state_cdr(i) for i in range(20)]


def test_writer_refuses_a_used_folder_and_an_unregistered_topic(tmp_path: Path):
    (tmp_path / "old").mkdir()
    (tmp_path / "old" / "x").write_text("keep me")
    with pytest.raises(BagError, match="not empty"):
        BagWriter(tmp_path / "old")
    assert (tmp_path / "old" / "x").read_text() == "keep me"
    with BagWriter(tmp_path / "new") as w, pytest.raises(BagError, match="not registered"):
        w.write("/nope", b"", 0)
    assert (tmp_path / "new" / "metadata.yaml").is_file()  # finished even though the block raised


def _bag_with(tmp_path: Path, n: int, name: str = "bag") -> Path:
    bag = tmp_path / name
    with BagWriter(bag) as w:
        w.add_topic("/bike/wheel_speeds", "sensor_msgs/msg/JointState", QOS)
        for i in range(n):
            w.write("/bike/wheel_speeds", joint_state_cdr(i), i * 10_000_000)
    return bag


def _chunks(bag: Path) -> list[tuple[int, int]]:
    """(end offset in the file, message count) of each chunk of a finished bag, from the chunk
    index that the mcap library reads (not this package's reader). The bags here log message i
    at i x 10 ms, so a chunk's count follows from its first and last log times."""
    from mcap.reader import make_reader

    with next(bag.glob("*.mcap")).open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    return [
        (
            c.chunk_start_offset + c.chunk_length,
            (c.message_end_time - c.message_start_time) // 10_000_000 + 1,
        )
        for c in summary.chunk_indexes
    ]


def _messages_in_whole_chunks(mcap: Path) -> int:
    """Messages of the chunks wholly in a torn file, by the mcap library's stream reader (it
    yields a chunk's messages only once the whole chunk is read, and stops at the torn end)."""
    import struct

    from mcap.exceptions import McapError
    from mcap.records import Message
    from mcap.stream_reader import StreamReader

    n = 0
    try:
        for record in StreamReader(mcap.open("rb")).records:
            n += isinstance(record, Message)
    except (struct.error, McapError):  # the torn end
        pass
    return n


def _rosbags_count(bag: Path) -> int:
    with AnyReader([bag]) as reader:
        return sum(1 for _ in reader.messages())


def test_a_cut_off_bag_is_rewritten_from_its_intact_chunks(tmp_path: Path):
    bag = tmp_path / "bag"
    w = BagWriter(bag)
    w.add_topic("/bike/wheel_speeds", "sensor_msgs/msg/JointState", QOS)
    for i in range(5000):  # two chunks and some
        w.write("/bike/wheel_speeds", joint_state_cdr(i), i * 10_000_000)
    w._file.flush()  # noqa: SLF001 - the full chunks are on disk, as when a logger is killed mid-run
    mcap = bag / w.mcap_name
    mcap.write_bytes(mcap.read_bytes()[:-100])  # and the last record torn
    assert not (bag / "metadata.yaml").exists()
    with pytest.raises(BagError, match="recover"):
        read_metadata(bag)
    scanned = ScanReport()
    kept = [m.data for m in read_messages(bag, report=scanned)]
    assert (
        not scanned.finished
        and scanned.chunks >= 2
        and scanned.problems()[0].startswith("unfinished")
    )
    intact = _messages_in_whole_chunks(mcap)  # counted before recovery rewrites the file
    assert 0 < intact < 5000
    r = recover(bag)
    assert r.rewritten and r.kept == len(kept) == intact and r.dropped_bytes > 0
    assert kept == [
        joint_state_cdr(i) for i in range(len(kept))
    ]  # every message of every intact chunk, in order
    assert r.original is not None and r.original.stat().st_size > 0  # nothing thrown away
    assert _rosbags_count(bag) == r.kept  # an independent reader opens it now
    assert (
        yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"][
            "message_count"
        ]
        == r.kept
    )
    report, problems = check(bag)
    assert problems == [] and report.intact


def test_a_damaged_chunk_is_found_skipped_with_a_count_and_dropped_by_recovery(tmp_path: Path):
    bag = _bag_with(tmp_path, 6000)
    chunks = _chunks(bag)
    mcap = next(bag.glob("*.mcap"))
    data = bytearray(mcap.read_bytes())
    mid = (chunks[0][0] + chunks[1][0]) // 2  # inside the second chunk's messages
    data[mid : mid + 64] = bytes(64)
    mcap.write_bytes(bytes(data))
    report, problems = check(bag)
    assert report.damaged_chunks == [1] and report.finished
    assert any(p.startswith("chunk 1 (bytes ") and "CRC mismatch" in p for p in problems)
    assert any("metadata.yaml says 6000" in p for p in problems)
    scanned = ScanReport()
    n = sum(1 for _ in read_messages(bag, report=scanned))
    assert scanned.damaged_chunks == [1] and n == 6000 - chunks[1][1]  # the other chunks, whole
    r = recover(bag)
    assert r.rewritten and r.damaged_chunks == 1 and r.kept == n
    assert 0 < r.damaged_messages <= chunks[1][1]  # as many as the torn chunk still parses
    assert _rosbags_count(bag) == n and check(bag)[1] == []


def test_what_is_not_a_bag_is_refused_in_one_line(tmp_path: Path):
    bag = tmp_path / "junk"
    bag.mkdir()
    (bag / "junk_0.mcap").write_bytes(bytes(range(256)) * 40)
    _, problems = check(bag)
    assert len(problems) == 1 and "not an MCAP file" in problems[0]
    with pytest.raises(BagError, match="not an MCAP file"):
        recover(bag)
    (bag / "junk_0.mcap").write_bytes(b"")
    with pytest.raises(BagError, match="empty"):
        recover(bag)
    with pytest.raises(BagError, match="not a folder"):
        recover(bag / "junk_0.mcap")
    with pytest.raises(BagError, match="no such bag folder"):
        recover(tmp_path / "nowhere")


@pytest.mark.parametrize(
    "content",
    [
        b"\x00\xff garbage \x81",
        b"",
        b"- just\n- a list\n",
        b"rosbag2_bagfile_information: 3\n",
        b"rosbag2_bagfile_information:\n  topics_with_message_count: [1]\n",
        b"key: [unclosed",
    ],
)
def test_a_corrupt_metadata_file_is_one_line_that_says_how_to_rebuild_it(
    tmp_path: Path, content: bytes
):
    bag = _bag_with(tmp_path, 10)
    (bag / "metadata.yaml").write_bytes(content)
    with pytest.raises(BagError) as exc:
        read_metadata(bag)
    assert "motoabs bag recover" in str(exc.value) and "\n" not in str(exc.value)
    assert (
        recover(bag).metadata["message_count"] == 10
    )  # the file was intact: metadata rebuilt from it


@pytest.mark.parametrize("damage", ["zero 4 KB in the middle", "truncate at 50 %", "random bytes"])
def test_a_damaged_bag_is_never_read_as_a_run_and_never_silently(
    tmp_path: Path, damage: str
) -> None:
    from motoabs_ros.bag.run import read_run
    from motoabs_ros.model.plant import load_plant_config

    bag = _bag_with(tmp_path, 8000)
    chunks = _chunks(bag)
    mcap = next(bag.glob("*.mcap"))
    data = bytearray(mcap.read_bytes())
    if damage.startswith("zero"):  # inside the second chunk (the message indexes between chunks
        # are not checksummed, and a sequential read does not need them)
        first, last = check(bag)[0].chunk_spans[1]
        mid = (first + last) // 2
        data[mid : mid + 4096] = bytes(4096)
        expect = 8000 - chunks[1][1]
    elif damage.startswith("truncate"):
        data = data[: len(data) // 2]
        expect = sum(n for end, n in chunks if end <= len(data))
    else:
        import random

        data = bytearray(random.Random(1).randbytes(len(data)))
        expect = 0
    mcap.write_bytes(bytes(data))
    report, problems = check(bag)
    assert problems  # found, and said
    scanned = ScanReport()
    n = sum(1 for _ in read_messages(bag, report=scanned))
    assert not scanned.intact and n == expect
    with pytest.raises(BagError):
        read_run(bag, load_plant_config())
    if damage != "random bytes":
        r = recover(bag)
        assert r.kept == n and _rosbags_count(bag) == n and check(bag)[1] == []


def _summary_cdr(node: str, published: dict[str, int]) -> bytes:
    """A node's summary on /diagnostics (``topics.summary_values``), by rosbags' own encoder."""
    from motoabs_ros.nodes import topics as T

    t = TYPES.types
    status = t["diagnostic_msgs/msg/DiagnosticStatus"](
        level=0,
        name=T.summary_name(node),
        message="summary",
        hardware_id="",
        values=[
            t["diagnostic_msgs/msg/KeyValue"](key=k, value=v)
            for k, v in T.summary_values(published, {}).items()
        ],
    )
    stamp = t["builtin_interfaces/msg/Time"](sec=9, nanosec=0)
    msg = t["diagnostic_msgs/msg/DiagnosticArray"](
        header=t["std_msgs/msg/Header"](stamp=stamp, frame_id=""), status=[status]
    )
    return bytes(TYPES.serialize_cdr(msg, "diagnostic_msgs/msg/DiagnosticArray"))


@pytest.mark.parametrize("held", [0, 4, 5])
def test_a_topic_short_of_what_its_node_published_is_a_named_problem(tmp_path: Path, held):
    """The plant's own summary in the bag says 5 wheel-speed samples went out: a bag holding
    none of them (the whole topic missing) or 4 fails ``bag check`` by name, though every CRC,
    the footer and metadata.yaml agree; holding all 5 passes, and says whose counts it checked."""
    from motoabs_ros.bag.run import check_bag

    bag = tmp_path / "bag"
    with BagWriter(bag) as w:
        w.add_topic("/bike/wheel_speeds", "sensor_msgs/msg/JointState", QOS)
        w.add_topic("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray", QOS)
        for i in range(held):
            w.write("/bike/wheel_speeds", joint_state_cdr(i), i * 10_000_000)
        w.write("/diagnostics", _summary_cdr("plant_node", {"/bike/wheel_speeds": 5}), 9 * 10**9)
    report, problems = check(bag)
    assert problems == [] and report.topics.get("/bike/wheel_speeds", 0) == held
    _, problems, compared = check_bag(bag)
    assert compared == ["plant_node"]
    from test_cli import motoabs_here

    res = motoabs_here("bag", "check", str(bag))
    if held == 5:
        assert problems == [] and res.returncode == 0
        assert "every topic holds what plant_node says it published" in res.stdout
    else:
        assert res.returncode == 1 and "plant_node says it published 5" in res.stderr
        what = "none of them" if held == 0 else str(held)
        assert problems == [
            f"/bike/wheel_speeds: plant_node says it published 5 messages, the bag holds {what}"
        ]


def test_a_bag_without_any_node_s_account_checks_its_file_alone(tmp_path: Path):
    from motoabs_ros.bag.run import check_bag

    _, problems, compared = check_bag(_bag_with(tmp_path, 12))
    assert problems == [] and compared == []


@pytest.mark.parametrize("damage", ["summary pointer", "summary byte", "appended bytes"])
def test_a_bag_another_reader_cannot_read_is_never_called_sound_and_recover_mends_it(
    tmp_path: Path, damage: str
):
    """Damage a sequential scan reads past (every chunk and its CRC intact, the footer there)
    but that the mcap library and rosbags, which go through the file's summary and index, do
    not: ``bag check`` names each reader that fails (a damaged summary record or bytes after
    the footer: the scan itself refuses the file), and ``recover`` rewrites the file (the
    original kept) instead of calling it intact; then every reader reads every message."""
    bag = _bag_with(tmp_path, 3000)
    mcap = next(bag.glob("*.mcap"))
    data = bytearray(mcap.read_bytes())
    footer = len(data) - 8 - 4 - 8 - 8  # footer: summary start, summary offset start, CRC; magic
    if damage == "summary pointer":
        data[footer] ^= 0x40
    elif damage == "summary byte":
        start = int.from_bytes(data[footer : footer + 8], "little")
        data[start + 3] ^= 0xFF  # inside the summary's first record
    else:
        data += b"\x00trailing bytes after the footer"
    mcap.write_bytes(bytes(data))
    report, problems = check(bag)
    assert problems  # never "ok"
    if damage == "summary pointer":  # the scan reads the file whole: the other readers say it
        assert all("cannot read it" in p or "reads" in p for p in problems), problems
        assert any(p.startswith("the mcap library") for p in problems)
    r = recover(bag)
    assert r.rewritten and r.kept == 3000 and r.original is not None and r.original.exists()
    assert check(bag)[1] == [] and _rosbags_count(bag) == 3000
