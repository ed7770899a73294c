"""Bag I/O without a running graph: definitions, writing, reading back with rosbags, recovery."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from motoabs_ros.bag.msgdefs import _field_types, full_definition, type_hash
from motoabs_ros.bag.reader import read_messages, read_metadata, recover
from motoabs_ros.bag.writer import BagWriter
from motoabs_ros.errors import BagError

QOS = [{"history": 1, "depth": 1000, "reliability": 1, "durability": 2, "deadline": {"sec": 0, "nsec": 0},
        "lifespan": {"sec": 0, "nsec": 0}, "liveliness": 1, "liveliness_lease_duration": {"sec": 0, "nsec": 0},
        "avoid_ros_namespace_conventions": False}]
TYPES = get_typestore(Stores.ROS2_JAZZY)


def joint_state_cdr(i: int) -> bytes:
    """A JointState serialised by rosbags' own encoder (independent of rclpy)."""
    js = TYPES.types["sensor_msgs/msg/JointState"]
    hdr = TYPES.types["std_msgs/msg/Header"](stamp=TYPES.types["builtin_interfaces/msg/Time"](sec=i, nanosec=5),
                                             frame_id="base_link")
    import numpy as np
    msg = js(header=hdr, name=["front_wheel", "rear_wheel"], position=np.array([], dtype=float),
             velocity=np.array([float(i), 2.0 * i]), effort=np.array([], dtype=float))
    return bytes(TYPES.serialize_cdr(msg, "sensor_msgs/msg/JointState"))


def test_field_types_skip_constants_and_primitives():
    text = "uint8 OK=0\nstring NAME = x\nstd_msgs/Header header\nKeyValue[] values\nfloat64[9] cov\nstring<=5 s\n"
    assert _field_types(text, "diagnostic_msgs") == ["std_msgs/msg/Header", "diagnostic_msgs/msg/KeyValue"]


def test_full_definition_holds_every_nested_type_once():
    text = full_definition("nav_msgs/msg/Odometry")
    deps = [ln[5:] for ln in text.splitlines() if ln.startswith("MSG: ")]
    assert len(deps) == len(set(deps))
    for t in ("std_msgs/msg/Header", "builtin_interfaces/msg/Time", "geometry_msgs/msg/PoseWithCovariance",
              "geometry_msgs/msg/Vector3", "geometry_msgs/msg/Quaternion"):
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
    assert meta["topics_with_message_count"][0]["topic_metadata"]["type"] == "sensor_msgs/msg/JointState"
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


def test_a_cut_off_bag_is_recovered(tmp_path: Path):
    bag = tmp_path / "bag"
    w = BagWriter(bag)
    w.add_topic("/bike/wheel_speeds", "sensor_msgs/msg/JointState", QOS)
    for i in range(3000):  # several chunks
        w.write("/bike/wheel_speeds", joint_state_cdr(i), i * 10_000_000)
    w._file.flush()  # noqa: SLF001 - the full chunks are on disk, as when a logger is killed mid-run
    size = (bag / w.mcap_name).stat().st_size
    cut = (bag / w.mcap_name).read_bytes()[: size - 100]  # the last record torn
    (bag / w.mcap_name).write_bytes(cut)
    assert not (bag / "metadata.yaml").exists()
    with pytest.raises(BagError, match="recover"):
        read_metadata(bag)
    meta = recover(bag)
    assert 0 < meta["message_count"] < 3000
    assert yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]["message_count"] \
        == meta["message_count"]
    stamps = [m.log_time_ns for m in read_messages(bag)]
    assert stamps == sorted(stamps) and len(stamps) == meta["message_count"]
