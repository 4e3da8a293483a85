"""The command post's exports: the GPX validates and puts everything where the map frame says, the GeoJSON too, and
the GeoTIFF's georeferencing takes a pixel to the same WGS84 point as the map frame does."""
import io
import math
import json
import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))
from rescue_command import export, protocol  # noqa: E402
from rescue_command.geo import MapFrame  # noqa: E402

FRAME = MapFrame(37.4806, -122.1820)
STATUS = {"tracks": {"zerg1": [[0.0, 0.0], [10.0, 0.0], [10.0, 5.0]], "responder1": [[1.0, 1.0]]},
          "tags": [{"uid": "E00700000000A001", "x": 10.0, "y": 0.0}],
          "victims": [{"id": 3, "x": 4.0, "y": 3.0, "state": 1, "agents": ["zerg2", "responder1"], "confidence": 0.9,
                       "first_seen": 1767225700.0, "detections": 4}],
          "reports": [{"agent": "responder1", "kind": "blockade", "description": "door jammed", "x": 2.0, "y": 8.0,
                       "t": 1767225710.0}],
          "map": None}


def test_gpx_validates_and_places_everything():
    data = export.gpx(STATUS, FRAME)
    b = protocol.parse_batch(data)  # GPX 1.1, extensions valid against the XSD
    names = [w.name for w in b.waypoints]
    assert names == ["tag E00700000000A001", "victim 3", "responder1: blockade"]
    tag = b.waypoints[0]
    assert tag.report.rfids[0].ids == [str(int("E00700000000A001", 16))]
    x, y = FRAME.to_map(tag.lat, tag.lon)
    assert (x, y) == (pytest.approx(10.0, abs=1e-6), pytest.approx(0.0, abs=1e-6))
    v = b.waypoints[1]
    assert "confirmed" in v.report.victims[0]["description"]
    assert v.report.agent_name == "zerg2"
    assert len(b.track_points) == 4  # responder1 1, then zerg1 3 (sorted by agent)
    x, y = FRAME.to_map(b.track_points[3].lat, b.track_points[3].lon)
    assert (x, y) == (pytest.approx(10.0, abs=1e-6), pytest.approx(5.0, abs=1e-6))


def test_geojson_is_lon_lat():
    g = json.loads(export.geojson(STATUS, FRAME))
    kinds = [f["properties"]["kind"] for f in g["features"]]
    assert kinds == ["track", "tag", "victim", "blockade"]  # responder1's one-point track is no LineString
    lon, lat = g["features"][2]["geometry"]["coordinates"]
    x, y = FRAME.to_map(lat, lon)
    assert (x, y) == (pytest.approx(4.0, abs=1e-3), pytest.approx(3.0, abs=1e-3))
    assert g["features"][2]["properties"]["state"] == "confirmed"


def test_geotiff_georeferencing_matches_the_map_frame(tmp_path):
    osgeo = pytest.importorskip("osgeo")  # noqa: F841  (python3-gdal, installed by make setup)
    from osgeo import gdal, osr
    from PIL import Image
    img = Image.new("L", (40, 20), 200)
    img.putpixel((30, 5), 0)  # an occupied cell: column 30, 5 rows from the top
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    info = {"resolution": 0.5, "origin": [-5.0, -2.0], "width": 40, "height": 20}
    path = str(tmp_path / "grid.tif")
    assert export.geotiff(path, buf.getvalue(), info, FRAME)
    ds = gdal.Open(path)
    assert ds.RasterXSize == 40 and ds.RasterYSize == 20
    assert ds.GetRasterBand(1).ReadAsArray()[5, 30] == 0
    gt = ds.GetGeoTransform()
    # The centre of that cell in the map: x = -5 + 30.5 * 0.5, y = -2 + (20 - 5.5) * 0.5.
    px, py = gt[0] + 30.5 * gt[1], gt[3] + 5.5 * gt[5]
    assert (px, py) == (pytest.approx(10.25), pytest.approx(5.25))
    srs = osr.SpatialReference(wkt=ds.GetProjection())
    wgs = osr.SpatialReference()
    wgs.ImportFromEPSG(4326)
    wgs.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    lon, lat, _ = osr.CoordinateTransformation(srs, wgs).TransformPoint(px, py)
    want_lat, want_lon = FRAME.to_wgs84(px, py)
    assert lat == pytest.approx(want_lat, abs=1e-7) and lon == pytest.approx(want_lon, abs=1e-7)


def test_a_grid_renders_north_up_with_unknown_grey():
    from PIL import Image
    # 3 x 2 cells, row 0 (the bottom) first: free, occupied, unknown / 50 %, free, unknown.
    png = export.grid_png(3, 2, (0, 100, -1, 50, 0, -1))
    img = Image.open(io.BytesIO(png))
    assert img.size == (3, 2)
    assert [img.getpixel((x, 1)) for x in range(3)] == [255, 0, 200]  # the bottom row is the image's last
    assert [img.getpixel((x, 0)) for x in range(3)] == [127, 255, 200]
    with pytest.raises(ValueError):
        export.grid_png(3, 2, (0, 0, 0))


def test_tag_reads_become_edges_in_the_responders_odom_frame():
    from rescue_command.edges import EdgeMaker
    # The responder entered at (10, 5) facing north (pi/2): its odom x axis is the map's +y.
    m = EdgeMaker("responder1", (10.0, 5.0, math.pi / 2), k_distance=0.05, sigma0=0.1)
    for y in (5.0, 6.0, 7.0, 8.0):
        m.fix(10.0, y)
    e = m.read("A1", 100.0, 10.0, 8.0)  # 3 m north of the entry = 3 m ahead in odom
    assert e["from_uid"] == "start/responder1" and e["to_uid"] == "A1"
    assert e["displacement"] == (pytest.approx(3.0), pytest.approx(0.0, abs=1e-12), 0.0)
    assert e["covariance"][0] == pytest.approx(0.1 ** 2 + (0.05 * 3.0) ** 2)
    assert m.read("A1", 101.0, 10.0, 8.2) is None  # the same tag again, still there
    for x in (10.0, 9.0, 8.0):
        m.fix(x, 8.0)
    e = m.read("A2", 110.0, 8.0, 8.0)  # 2 m west in the map = 2 m to the left (+y) in odom
    assert e["from_uid"] == "A1" and (e["t_from"], e["t_to"]) == (100.0, 110.0)
    assert e["displacement"][:2] == (pytest.approx(0.0, abs=1e-12), pytest.approx(2.0))
    assert e["covariance"][4] == pytest.approx(0.1 ** 2 + (0.05 * 2.0) ** 2)
