"""The command post's exports of the mission, for tools outside ROS, from the status the command post holds (the
status page's JSON: corrected tracks, tags, victims, responders' reports, the global grid):

- GPX 1.1 (gpxpy) with the rescue extension: a track per agent, a waypoint per tag (RFID) and per victim (Victim
  with its state in the description), each responder report as it came; the document is parsed back and its
  extensions validated against the XSD (protocol.parse_batch) before it is written;
- GeoJSON (RFC 7946, WGS84 lon/lat): LineStrings for the tracks, Points for tags, victims and reports;
- the global grid as GeoTIFF (GDAL), georeferenced in the azimuthal equidistant projection about the mission's
  geo_origin, which is exactly the map frame (x east, y north: distance and azimuth from the origin), beside the
  map_server PGM + YAML that the station writes already.
KML comes with the demo report (simplekml, scripts/rescue_report/exporters.py)."""
import datetime
import json
import os

import gpxpy.gpx

from . import protocol
from .wearable import rescue_extension

STATES = ["to review", "confirmed", "discarded"]


def _utc(t):
    return datetime.datetime.fromtimestamp(t, datetime.timezone.utc) if t else None


def gpx(status, frame):
    """The mission as GPX 1.1 bytes, validated."""
    g = gpxpy.gpx.GPX()
    g.creator = "rescue_command export"
    g.nsmap["rw"] = protocol.RESCUE
    for agent in sorted(status.get("tracks", {})):
        trk = gpxpy.gpx.GPXTrack(name=agent)
        seg = gpxpy.gpx.GPXTrackSegment()
        for x, y in status["tracks"][agent]:
            lat, lon = frame.to_wgs84(x, y)
            seg.points.append(gpxpy.gpx.GPXTrackPoint(lat, lon))
        trk.segments.append(seg)
        g.tracks.append(trk)
    for t in status.get("tags", []):
        lat, lon = frame.to_wgs84(t["x"], t["y"])
        w = gpxpy.gpx.GPXWaypoint(lat, lon, name="tag " + t["uid"])
        try:
            w.extensions.append(rescue_extension({"rfids": [{"ids": [str(int(t["uid"], 16))]}]}))
        except ValueError:  # not a hex UID: the name says it
            pass
        g.waypoints.append(w)
    for v in status.get("victims", []):
        lat, lon = frame.to_wgs84(v["x"], v["y"])
        desc = "victim %d, %s, found by %s, confidence %.2f" % (
            v["id"], STATES[v["state"]], ", ".join(v["agents"]), v["confidence"])
        w = gpxpy.gpx.GPXWaypoint(lat, lon, name="victim %d" % v["id"], description=desc, time=_utc(v["first_seen"]))
        w.extensions.append(rescue_extension({"agent_name": v["agents"][0] if v["agents"] else None,
                                              "victims": [{"description": desc}]}))
        g.waypoints.append(w)
    for r in status.get("reports", []):
        lat, lon = frame.to_wgs84(r["x"], r["y"])
        g.waypoints.append(gpxpy.gpx.GPXWaypoint(lat, lon, name="%s: %s" % (r["agent"], r["kind"]),
                                                 description=r.get("description") or None, time=_utc(r["t"])))
    data = g.to_xml(version="1.1").encode("utf-8")
    protocol.parse_batch(data)  # ProtocolError if anything in it breaks the protocol or the XSD
    return data


def geojson(status, frame):
    feats = []

    def lonlat(x, y):
        lat, lon = frame.to_wgs84(x, y)
        return [round(lon, 8), round(lat, 8)]
    for agent, pts in sorted(status.get("tracks", {}).items()):
        if len(pts) >= 2:
            feats.append({"type": "Feature", "properties": {"kind": "track", "agent": agent},
                          "geometry": {"type": "LineString", "coordinates": [lonlat(x, y) for x, y in pts]}})
    for t in status.get("tags", []):
        feats.append({"type": "Feature", "properties": {"kind": "tag", "uid": t["uid"]},
                      "geometry": {"type": "Point", "coordinates": lonlat(t["x"], t["y"])}})
    for v in status.get("victims", []):
        feats.append({"type": "Feature", "properties": {"kind": "victim", "id": v["id"], "state": STATES[v["state"]],
                                                        "agents": v["agents"], "confidence": v["confidence"]},
                      "geometry": {"type": "Point", "coordinates": lonlat(v["x"], v["y"])}})
    for r in status.get("reports", []):
        feats.append({"type": "Feature", "properties": {"kind": r["kind"], "agent": r["agent"],
                                                        "description": r.get("description")},
                      "geometry": {"type": "Point", "coordinates": lonlat(r["x"], r["y"])}})
    return json.dumps({"type": "FeatureCollection", "features": feats}, indent=1).encode()


def geotiff(path, png_bytes, info, frame):
    """The grid image (PNG, row 0 at the top) as a GeoTIFF at path; False if GDAL is missing."""
    try:
        from osgeo import gdal, osr
    except ImportError:
        return False
    import io

    from PIL import Image
    img = Image.open(io.BytesIO(png_bytes)).convert("L")
    w, h = img.size
    drv = gdal.GetDriverByName("GTiff")
    ds = drv.Create(path, w, h, 1, gdal.GDT_Byte, options=["COMPRESS=DEFLATE"])
    res, (ox, oy) = info["resolution"], info["origin"]
    ds.SetGeoTransform((ox, res, 0.0, oy + h * res, 0.0, -res))
    srs = osr.SpatialReference()
    srs.ImportFromProj4("+proj=aeqd +lat_0=%.10f +lon_0=%.10f +x_0=0 +y_0=0 +datum=WGS84 +units=m +no_defs"
                        % (frame.lat0, frame.lon0))
    ds.SetProjection(srs.ExportToWkt())
    band = ds.GetRasterBand(1)
    band.WriteRaster(0, 0, w, h, img.tobytes())
    band.SetDescription("occupancy: 0 occupied, 255 free, 200 unknown")
    ds.FlushCache()
    ds = None
    return True


def grid_png(width, height, data):
    """An occupancy grid (nav_msgs/OccupancyGrid cells, row-major from the bottom row, -1 unknown, 0..100 occupied
    probability in %) as a PNG: free white, occupied black, unknown grey (200), north up."""
    import array
    import io

    from PIL import Image  # Debian's python3-pil
    if width * height == 0 or len(data) != width * height:
        raise ValueError("a grid of %dx%d with %d cells" % (width, height, len(data)))
    raw = array.array("b", data).tobytes()  # int8: -1 is byte 255
    lut = bytes([255 - (255 * v + 50) // 100 if v <= 100 else 200 for v in range(256)])  # exact, half up
    img = Image.frombytes("L", (width, height), raw.translate(lut)).transpose(Image.FLIP_TOP_BOTTOM)
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()


def write_all(directory, status, frame, map_png=None):
    """mission.gpx, mission.geojson and (with a grid) global_grid.tif in directory; returns the paths written."""
    os.makedirs(directory, exist_ok=True)
    out = []
    for name, data in (("mission.gpx", gpx(status, frame)), ("mission.geojson", geojson(status, frame))):
        path = os.path.join(directory, name)
        with open(path + ".part", "wb") as f:
            f.write(data)
        os.replace(path + ".part", path)
        out.append(path)
    if map_png and status.get("map"):
        path = os.path.join(directory, "global_grid.tif")
        if geotiff(path, map_png, status["map"], frame):
            out.append(path)
    return out
