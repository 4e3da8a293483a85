"""A CARMEN log (FLASER lines: scan + odometry pose + timestamp) as a bag a generic ROS robot would record:
/scan (sensor_msgs/LaserScan, frame laser), /odom (nav_msgs/Odometry, odom -> base_link), /tf (the robot's own
odom -> base_link), /tf_static (base_link -> laser from the FLASER laser and robot poses), and scripted tag reads on
/rfid/detections (rescue_msgs/RfidDetection, frame rfid_antenna) at the scans nearest given times: a CARMEN log has
no RFID reader, the schedule says when the robot stood on which tag. ROS messages via rosbag, no master.
"""

import gzip
import math

import yaml

NO_RETURN = 81.9  # m: SICK LMS "no return" in CARMEN logs (81.91)


class CarmenError(Exception):
    pass


def read_flaser(path, start=0.0, end=float("inf")):
    """[(t, ranges, laser_pose, odom_pose)] of the FLASER lines with t - t_first in [start, end)."""
    opener = gzip.open if path.endswith(".gz") else open
    out, t_first = [], None
    try:
        with opener(path, "rt") as f:
            for k, line in enumerate(f, 1):
                p = line.split()
                if not p or p[0] != "FLASER":
                    continue
                try:
                    n = int(p[1])
                    ranges = [float(v) for v in p[2:2 + n]]
                    rest = [float(v) for v in p[2 + n:2 + n + 7]]
                except (ValueError, IndexError):
                    raise CarmenError("%s:%d: a FLASER line that does not parse" % (path, k))
                if len(ranges) != n or len(rest) < 7:
                    raise CarmenError("%s:%d: a FLASER line with %d of %d ranges or without its poses" % (path, k, len(ranges), n))
                t = rest[6]
                if t_first is None:
                    t_first = t
                if start <= t - t_first < end:
                    out.append((t, ranges, tuple(rest[0:3]), tuple(rest[3:6])))
    except OSError as e:
        raise CarmenError("%s cannot be read: %s" % (path, e.strerror))
    if not out:
        raise CarmenError("%s: no FLASER line in [%g, %g) s" % (path, start, end))
    return out, t_first


def load_tags(path):
    """{uid: [t, ...]} of a tag schedule: tags: [{uid: E0..., reads: [s after the log's first scan, ...]}]."""
    with open(path) as f:
        doc = yaml.safe_load(f) or {}
    tags = {}
    for k, t in enumerate(doc.get("tags") or []):
        uid = str(t.get("uid", ""))
        if len(uid) != 16 or any(c not in "0123456789ABCDEF" for c in uid):
            raise CarmenError("%s: tags[%d].uid must be 16 upper-case hex digits, not %r" % (path, k, uid))
        tags[uid] = sorted(float(v) for v in t.get("reads") or [])
    return tags


def _quat(yaw):
    from geometry_msgs.msg import Quaternion
    return Quaternion(0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw))


def write_bag(flaser, t_first, out, tags=None, fov=math.pi):
    """Writes the bag; returns a summary dict."""
    import rosbag
    import rospy
    from geometry_msgs.msg import TransformStamped
    from nav_msgs.msg import Odometry
    from rescue_msgs.msg import RfidDetection
    from sensor_msgs.msg import LaserScan
    from tf2_msgs.msg import TFMessage

    tags = tags or {}
    reads = 0
    times = [t for t, _, _, _ in flaser]
    # Each scheduled read at the scan nearest its time.
    scheduled = {}
    for uid, when in tags.items():
        for w in when:
            k = min(range(len(times)), key=lambda i: abs(times[i] - t_first - w))
            scheduled.setdefault(k, []).append(uid)
    with rosbag.Bag(out, "w", compression=rosbag.Compression.BZ2) as bag:
        # The laser's mount from the first line's laser and robot poses (CARMEN gives both).
        _, _, lp, op = flaser[0]
        c, s = math.cos(op[2]), math.sin(op[2])
        dx, dy = lp[0] - op[0], lp[1] - op[1]
        mount = TransformStamped()
        mount.header.stamp = rospy.Time.from_sec(flaser[0][0])
        mount.header.frame_id, mount.child_frame_id = "base_link", "laser"
        mount.transform.translation.x, mount.transform.translation.y = c * dx + s * dy, -s * dx + c * dy
        mount.transform.rotation = _quat(math.atan2(math.sin(lp[2] - op[2]), math.cos(lp[2] - op[2])))
        bag.write("/tf_static", TFMessage([mount]), mount.header.stamp)
        for k, (t, ranges, _lp, pose) in enumerate(flaser):
            stamp = rospy.Time.from_sec(t)
            scan = LaserScan()
            scan.header.stamp, scan.header.frame_id = stamp, "laser"
            scan.angle_min, scan.angle_max = -0.5 * fov, 0.5 * fov
            scan.angle_increment = fov / (len(ranges) - 1)
            scan.range_min, scan.range_max = 0.05, NO_RETURN - 0.01
            scan.ranges = [r if r < NO_RETURN else float("inf") for r in ranges]
            odom = Odometry()
            odom.header.stamp, odom.header.frame_id, odom.child_frame_id = stamp, "odom", "base_link"
            odom.pose.pose.position.x, odom.pose.pose.position.y = pose[0], pose[1]
            odom.pose.pose.orientation = _quat(pose[2])
            tf = TransformStamped()
            tf.header.stamp, tf.header.frame_id, tf.child_frame_id = stamp, "odom", "base_link"
            tf.transform.translation.x, tf.transform.translation.y = pose[0], pose[1]
            tf.transform.rotation = odom.pose.pose.orientation
            bag.write("/odom", odom, stamp)
            bag.write("/tf", TFMessage([tf]), stamp)
            bag.write("/scan", scan, stamp)
            for uid in scheduled.get(k, []):
                d = RfidDetection()
                d.header.stamp, d.header.frame_id = stamp, "rfid_antenna"
                d.uid = uid
                d.pose.pose.orientation.w = 1.0
                d.rssi = float("nan")
                bag.write("/rfid/detections", d, stamp)
                reads += 1
    return {"scans": len(flaser), "seconds": times[-1] - times[0], "tag_reads": reads, "tags": len(tags)}
