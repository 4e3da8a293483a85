"""WGS84 <-> the mission's map frame (x east, y north, m, at the scenario's geo_origin), by GeographicLib's geodesics
(the inverse problem from the origin gives distance and azimuth; the direct problem goes back), the same convention
as the demo report's exporters and rescue_sim's geo_origin."""
import math

from geographiclib.geodesic import Geodesic


class MapFrame:
    def __init__(self, latitude, longitude, altitude=0.0):
        self.lat0, self.lon0, self.alt0 = float(latitude), float(longitude), float(altitude)

    @staticmethod
    def from_origin(origin):
        """origin: a scenario's geo_origin {latitude, longitude, altitude}."""
        return MapFrame(origin["latitude"], origin["longitude"], origin.get("altitude", 0.0))

    def to_map(self, lat, lon):
        g = Geodesic.WGS84.Inverse(self.lat0, self.lon0, lat, lon)
        a = math.radians(g["azi1"])
        return g["s12"] * math.sin(a), g["s12"] * math.cos(a)

    def to_wgs84(self, x, y):
        d = math.hypot(x, y)
        if d == 0.0:
            return self.lat0, self.lon0
        g = Geodesic.WGS84.Direct(self.lat0, self.lon0, math.degrees(math.atan2(x, y)), d)
        return g["lat2"], g["lon2"]
