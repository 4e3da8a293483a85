"""Same scenario and seed -> byte-identical bag; another seed -> another bag."""
import hashlib
import os
import subprocess
import tempfile

RECORD = os.environ["RECORD_SCENARIO"]
SCENARIO = os.path.join(os.environ["SIM_DIR"], "test", "data", "arena.yaml")


def record(path, seed=None):
    cmd = [RECORD, "--scenario", SCENARIO, "--output", path, "--duration", "6"]
    if seed is not None:
        cmd += ["--seed", str(seed)]
    subprocess.run(cmd, check=True, stdout=subprocess.PIPE)
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def test_same_seed_gives_identical_bytes():
    with tempfile.TemporaryDirectory() as d:
        a = record(os.path.join(d, "a.bag"))
        b = record(os.path.join(d, "b.bag"))
        assert a == b
        c = record(os.path.join(d, "c.bag"), seed=8)
        assert c != a


def test_bag_holds_every_sensor_topic():
    import rosbag
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "a.bag")
        record(path)
        with rosbag.Bag(path) as bag:
            topics = bag.get_type_and_topic_info().topics
    expected = {
        "/clock": "rosgraph_msgs/Clock",
        "/zerg1/scan": "sensor_msgs/LaserScan",
        "/zerg1/imu/data": "sensor_msgs/Imu",
        "/zerg1/wheel_encoders": "rescue_msgs/WheelEncoders",
        "/zerg1/rfid/detections": "rescue_msgs/RfidDetection",
        "/zerg1/camera_color/image_raw": "sensor_msgs/Image",
        "/zerg1/camera_thermal/image_raw": "sensor_msgs/Image",
        "/lurker1/scan_tilt": "sensor_msgs/LaserScan",
        "/lurker1/mcu_state": "rescue_msgs/McuState",
        "/responder1/imu/data": "sensor_msgs/Imu",
        "/sim/zerg1/ground_truth": "nav_msgs/Odometry",
        "/sim/tag_drops": "rescue_msgs/RfidDetection",
        "/sim/radio": "rescue_msgs/RadioLinks",
        "/sim/map": "nav_msgs/OccupancyGrid",
        "/tf_static": "tf2_msgs/TFMessage",
    }
    for topic, msg_type in expected.items():
        assert topic in topics, topic
        assert topics[topic].msg_type == msg_type, topic
    # 6 s: laser at 10 Hz, IMU at 100 Hz.
    assert topics["/zerg1/scan"].message_count == 60
    assert topics["/zerg1/imu/data"].message_count == 600
