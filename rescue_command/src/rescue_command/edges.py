"""A wearable's tag reads as RFID-SLAM edges (thesis 4.3; rescue_msgs/RfidEdge): the displacement between two
consecutive reads of one responder, from the positions its wearable reported at them (its GPS / PDR estimate, in
the map frame as the wearable placed it), expressed in the responder's odom frame (the map frame turned back by the
responder's entry pose, which is where the wearable's estimate is anchored).

A GPX fix carries no heading, so every read's frame is taken parallel to the odom axes (theta = 0): the chain of
edges still composes exactly to the reported positions, and the station, whose loop edges give a tag no heading
(loop_sigma_theta_human), corrects positions only. The covariance grows with the distance walked between the reads,
as dead reckoning does: sigma_xy^2 = sigma0^2 + (k * d)^2 per axis, sigma_theta fixed.
"""
import math


class EdgeMaker:
    def __init__(self, agent, start, k_distance=0.05, sigma0=0.10, sigma_theta=0.5):
        self.agent = agent
        self.x0, self.y0, self.th0 = start
        self.k, self.s0, self.sth = k_distance, sigma0, sigma_theta
        self.last = None  # (uid, t, x, y) in odom, of the previous read
        self.walked = 0.0
        self.track = None  # the last fix, for the distance walked

    def to_odom(self, x, y):
        c, s = math.cos(self.th0), math.sin(self.th0)
        dx, dy = x - self.x0, y - self.y0
        return c * dx + s * dy, -s * dx + c * dy

    def fix(self, x, y):
        """A track fix (map): accumulates the distance walked since the last read."""
        p = self.to_odom(x, y)
        if self.track is not None:
            self.walked += math.hypot(p[0] - self.track[0], p[1] - self.track[1])
        self.track = p

    def read(self, uid, t, x, y):
        """A tag read at (x, y) in the map at time t -> the edge (a dict with RfidEdge's fields), or None for the same
        tag read again without having walked away (the station's edges connect different reads)."""
        p = self.to_odom(x, y)
        if self.last is not None and self.last[0] == uid and math.hypot(p[0] - self.last[2], p[1] - self.last[3]) < 1.0:
            return None
        if self.last is None:
            from_uid, t_from, fx, fy = "start/" + self.agent, t, 0.0, 0.0
        else:
            from_uid, t_from, fx, fy = self.last
        d = math.hypot(p[0] - fx, p[1] - fy)
        walked = max(d, self.walked)
        var = self.s0 ** 2 + (self.k * walked) ** 2
        edge = dict(agent=self.agent, from_uid=from_uid, to_uid=uid, t_from=t_from, t_to=t,
                    displacement=(p[0] - fx, p[1] - fy, 0.0),
                    covariance=[var, 0.0, 0.0, 0.0, var, 0.0, 0.0, 0.0, self.sth ** 2])
        self.last = (uid, t, p[0], p[1])
        self.walked = 0.0
        return edge
