"""The report's parts on hand-checked cases: evo's errors on trajectories with a known offset, the TUM, GPX and KML
files read back by their own libraries, and configuration values taken from the run's parameters, not typed in."""
import math
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from rescue_report import exporters, link_delivery, map_quality, metrics, readers, report  # noqa: E402

T0 = 1767225600.0


def straight(n=101, dt=0.1, speed=0.5, dy=0.0, t_shift=0.0, var=None):
    """Along x at `speed` m/s from the origin, offset dy in y; optional variances (x, y, yaw)."""
    out = []
    for k in range(n):
        t = T0 + k * dt + t_shift
        p = (t, speed * k * dt, dy, 0.0)
        out.append(p + var if var else p)
    return out


def test_ape_of_a_constant_offset_is_the_offset():
    truth = straight()
    est = straight(dy=0.3, t_shift=0.01, var=(0.01, 0.01, 0.0))  # sigma 0.141 m: 0.3 m lies outside 2 sigma
    e = metrics.TrajectoryErrors(truth, est, variances=est)
    s = e.summary(metrics.path_length(truth))
    assert s["samples"] == 101
    assert s["ate_rms_m"] == pytest.approx(0.3, abs=1e-9)
    assert s["final_m"] == pytest.approx(0.3, abs=1e-9)
    assert s["distance_m"] == pytest.approx(5.0, abs=1e-9)
    assert s["final_pct_of_distance"] == pytest.approx(6.0, abs=1e-6)
    assert s["yaw_rms_deg"] == pytest.approx(0.0, abs=1e-9)
    assert s["rpe_rms_m_per_m"] == pytest.approx(0.0, abs=1e-9)  # the offset does not grow
    assert s["within_2sigma"] == 0.0
    wide = metrics.TrajectoryErrors(truth, straight(dy=0.3, var=(0.04, 0.04, 0.0)), variances=straight(dy=0.3, var=(0.04, 0.04, 0.0)))
    assert wide.summary(5.0)["within_2sigma"] == 1.0  # sigma 0.283 m: 0.3 m lies inside 2 sigma


def test_a_heading_offset_shows_in_ape_and_yaw_not_in_rpe():
    truth = straight()
    est = [(t, x * math.cos(0.1), x * math.sin(0.1), 0.1) for t, x, _, _ in truth]  # 0.1 rad off from the start
    s = metrics.TrajectoryErrors(truth, est).summary(5.0)
    assert s["yaw_rms_deg"] == pytest.approx(math.degrees(0.1), rel=1e-6)
    assert s["final_m"] == pytest.approx(2 * 5.0 * math.sin(0.05), rel=1e-6)  # chord of the 0.1 rad arc at 5 m
    assert s["rpe_rms_m_per_m"] == pytest.approx(0.0, abs=1e-9)  # each metre's own motion is right


def test_a_scale_error_shows_in_rpe_per_metre():
    truth = straight()
    est = [(t, 1.1 * x, y, th) for t, x, y, th in truth]  # 10 % too long
    s = metrics.TrajectoryErrors(truth, est).summary(5.0)
    assert s["rpe_rms_m_per_m"] == pytest.approx(0.1, abs=0.006)  # 0.1 x the pair's distance (evo picks 0.95-1 m)
    assert s["final_m"] == pytest.approx(0.5, rel=1e-6)


def test_samples_further_than_max_dt_from_truth_are_not_compared():
    truth = straight(dt=0.5, n=11)
    est = straight(dt=0.5, n=11, t_shift=0.2)  # 0.2 s > 0.05 s from every truth stamp
    with pytest.raises(Exception):
        metrics.TrajectoryErrors(truth, est)


def test_odometry_goes_into_the_map_through_the_start():
    est = [(T0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0)]
    (t, x, y, th, *_), = metrics.to_map(est, (2.0, 3.0, math.pi / 2))
    assert (x, y, th) == pytest.approx((2.0, 4.0, math.pi / 2))


def test_rfid_slam_compares_over_the_corrected_span():
    truth = straight()
    odom = straight(dy=0.5)
    corrected = [p for p in straight(dy=0.1)][:51]  # the station's path ends half way
    before, after = metrics.before_and_after(truth, odom, corrected)
    assert len(before) == len(after) == 51
    assert metrics.rms(before) == pytest.approx(0.5) and metrics.rms(after) == pytest.approx(0.1)


def test_height_and_radio():
    assert metrics.height_errors([(T0, 0.0), (T0 + 1, 1.0)], [(T0 + 0.02, 0.1), (T0 + 0.99, 1.3)]) == pytest.approx((math.sqrt(0.05), 0.3, 0.3))
    assert metrics.height_errors([], [(T0, 0.0)]) is None
    radio = [(T0, [("station", "zerg1", True), ("zerg1", "zerg2", True)]), (T0 + 1, [("zerg1", "station", False)])]
    assert metrics.radio_connected_fraction(radio) == {"zerg1": 0.5}


def test_tum_file_reads_back_with_evo(tmp_path):
    from evo.tools import file_interface
    est = [(T0 + k, 0.1 * k, -0.2 * k, 0.3) for k in range(5)]
    path = str(tmp_path / "x.tum")
    exporters.write_tum(path, est)
    back = file_interface.read_tum_trajectory_file(path)
    assert np.allclose(back.timestamps, [p[0] for p in est])
    assert np.allclose(back.positions_xyz[:, :2], [(p[1], p[2]) for p in est])
    w, z = back.orientations_quat_wxyz[0][0], back.orientations_quat_wxyz[0][3]
    assert 2 * math.atan2(z, w) == pytest.approx(0.3)


def test_gpx_and_kml_read_back_where_they_belong(tmp_path):
    import gpxpy
    from lxml import etree
    geo = exporters.Geo({"latitude": 47.99, "longitude": 7.85, "altitude": 250.0})
    # 1000 m north and 1000 m east of the origin, by the geodesic, not a flat earth.
    lat, lon = geo(0.0, 1000.0)
    assert lat - 47.99 == pytest.approx(1000.0 / 111195.0, rel=2e-3) and lon == pytest.approx(7.85)
    lat_e, lon_e = geo(1000.0, 0.0)
    assert (lon_e - 7.85) * 111195.0 * math.cos(math.radians(47.99)) == pytest.approx(1000.0, rel=3e-3)
    tracks = [("zerg1 ground truth", [(T0, 0.0, 0.0), (T0 + 1, 0.0, 1000.0)])]
    wpts = [("victim 1", "victim (temperature 36.5 C)", 1000.0, 0.0, None)]
    exporters.write_gpx(str(tmp_path / "t.gpx"), geo, tracks, wpts)
    with open(tmp_path / "t.gpx") as f:
        g = gpxpy.parse(f)
    assert g.tracks[0].name == "zerg1 ground truth" and len(g.tracks[0].segments[0].points) == 2
    p = g.tracks[0].segments[0].points[1]
    assert (p.latitude, p.longitude) == pytest.approx((lat, lon), abs=1e-7)
    assert p.time.timestamp() == pytest.approx(T0 + 1)
    assert g.waypoints[0].name == "victim 1" and g.waypoints[0].longitude == pytest.approx(lon_e, abs=1e-7)
    exporters.write_kml(str(tmp_path / "t.kml"), geo, tracks, wpts)
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    doc = etree.parse(str(tmp_path / "t.kml"))
    coords = doc.findall(".//k:LineString/k:coordinates", ns)[0].text.split()
    assert len(coords) == 2
    lon1, lat1, alt1 = map(float, coords[1].split(","))
    assert (lat1, lon1, alt1) == pytest.approx((lat, lon, 250.0), abs=1e-6)
    assert doc.findall(".//k:Placemark/k:name", ns)[-1].text == "victim 1"


def test_configuration_in_the_text_comes_from_the_run(tmp_path):
    params = readers.Parameters({"station": {"rfid_slam_station": {"optimizer": "gn"}, "global_grid": {"keyframe_distance": 0.45}},
                                 "lurker1": {"elevation_mapper": {"cells": 200, "cell_size": 0.05}},
                                 "zerg1": {"mcu": {"data_timeout": 0.7, "device_clock_is_ros_time": True}}})
    drivers = {"zerg1": {"mcu": {"watchdog (ms)": "250", "watchdog trips": "2"}}}
    facts = report.Facts(params, drivers, {"lurker1": math.radians(30.0)})
    assert facts.watchdog_ms == 250 and facts.mcu_data_timeout == 0.7 and facts.keyframe_distance == 0.45
    assert facts.elevation_size_m == pytest.approx(10.0) and facts.tilt_deg == pytest.approx(30.0)
    lines, summary = [], {}
    report.drivers_section(lines, drivers, set(), facts, summary)
    text = "\n".join(lines)
    assert "250 ms" in text and "MCU 0.7 s" in text and "simulation clock" in text
    assert summary["drivers"]["zerg1"]["watchdog_trips"] == 2
    lines = []
    report.rfid_section(lines, [{"agent": "zerg1", "type": "zerg", "tags_read": 3, "before_rms_m": 1.0, "after_rms_m": 0.5,
                                 "before": np.array([1.0]), "after": np.array([0.5])}], facts)
    assert "optimised by Gauss-Newton on CHOLMOD" in "\n".join(lines)
    os.makedirs(tmp_path / "maps")
    for name in ("global_grid.png", "lurker1_elevation_height.png"):
        (tmp_path / "maps" / name).write_bytes(b"")
    lines = []
    report.maps_section(lines, str(tmp_path), facts, None, {})
    text = "\n".join(lines)
    assert "every 0.45 m" in text and "30 degrees down" in text and "local 10 m square" in text
    # Nothing recorded: the text says so rather than inventing a figure.
    bare = report.Facts(readers.Parameters({}), {}, {})
    lines = []
    report.maps_section(lines, str(tmp_path), bare, None, {})
    assert "(not recorded)" in "\n".join(lines)


def test_parameters_file(tmp_path):
    (tmp_path / "p.yaml").write_text("zerg1:\n  mcu:\n    data_timeout: 0.5\n")
    p = readers.Parameters.load(str(tmp_path / "p.yaml"))
    assert p.get("/zerg1/mcu/data_timeout") == 0.5 and p.get("/zerg1/mcu/nothing") is None
    assert p.first(["/zerg2/mcu/data_timeout", "/zerg1/mcu/data_timeout"]) == 0.5
    assert readers.Parameters.load(str(tmp_path / "missing.yaml")).get("/a") is None


def test_position_at_interpolates_and_refuses_outside_or_across_gaps():
    s = [(0.0, 0.0, 0.0), (1.0, 2.0, 4.0), (5.0, 2.0, 4.0)]
    assert metrics.position_at(s, 0.25) == pytest.approx((0.5, 1.0))
    assert metrics.position_at(s, 1.0) == pytest.approx((2.0, 4.0))
    assert metrics.position_at(s, 3.0) is None  # a 4 s gap
    assert metrics.position_at(s, -0.1) is None and metrics.position_at(s, 5.1) is None and metrics.position_at([], 0) is None


def test_victim_section_separates_the_robots_error_from_the_placement(tmp_path):
    # The robot drives along y = 0; its odometry believes y = 0.4, the corrected path y = 0.1. A victim at (3, 2),
    # reported before correction at (3, 2.4) and after it at (3, 2.1); a poster reported at (9, 9) is a false alarm.
    run = readers.Run()
    run.truth["zerg1"] = straight()
    run.odom["zerg1"] = straight(dy=0.4)
    run.starts["zerg1"] = (0.0, 0.0, 0.0)
    run.corrected["zerg1"] = straight(dy=0.1)
    base = dict(agents=["zerg1"], first_seen=T0 + 6.0, confidence=0.9, state=0, detections=3, tag="E0A1", color=None,
                thermal=None)
    run.victims = [dict(base, id=1, position=(3.0, 2.4), corrected=(3.0, 2.1)),
                   dict(base, id=2, position=(9.0, 9.4), corrected=(9.0, 9.0))]
    scenario = {"victims": [{"id": 1, "x": 3.0, "y": 2.0, "skin": True, "face": False, "motion": True}],
                "fakes": [{"type": "face", "x": 9.0, "y": 8.0}]}
    lines, summary = [], {}
    report.victims_section(lines, str(tmp_path), scenario, run, T0, summary)
    text = "\n".join(lines)
    assert "| 1 at (3.0, 2.0) | skin+motion | yes (#1, 3 detections) | zerg1 | 6 | 0.90 | 0.40 | 0.10 | 0.40 / 0.10 |" in text
    assert "| #2 | (9.0, 9.0) | zerg1 | 0.90 | face at 1.0 m |" in text
    assert summary["victims"] == {"true": 1, "found": 1, "false_alarms": 1, "mean_error_before_m": pytest.approx(0.4),
                                  "mean_error_after_m": pytest.approx(0.1)}


def test_annotations_time_inside_before_and_after_the_mark():
    # zerg1 drives along y = 0 at 0.5 m/s through the square x in [2, 3] (inside from t = 4 to 6 s), the mark comes
    # at t = 10 s, and from t = 20 s it stands inside for 3 s.
    run = readers.Run()
    run.truth["zerg1"] = straight(n=201, dt=0.1) + [(T0 + 20.0 + k * 0.1, 2.5, 0.0, 0.0) for k in range(31)]
    run.annotations = [dict(id=4, type="blocked", label="rubble", t=T0 + 10.0,
                            polygon=[(2.0, -0.5), (3.0, -0.5), (3.0, 0.5), (2.0, 0.5)])]
    lines, summary = [], {}
    report.annotations_section(lines, run, ["zerg1"], T0, summary)
    text = "\n".join(lines)
    # Before: x in (2, 3) between t = 4 and 6 s: 2 s (less a sample at each end). After (t >= 15): 20 .. 23 s there.
    assert summary["annotations"][0]["before_s"] == pytest.approx(1.9, abs=0.11)
    assert summary["annotations"][0]["after_s"] == pytest.approx(3.0, abs=0.01)
    assert "| 4 | blocked | rubble | 10 |" in text
    assert report.inside((2.5, 0.0), run.annotations[0]["polygon"]) and not report.inside((3.5, 0.0), run.annotations[0]["polygon"])


def test_command_post_section_counts_the_store_and_places_the_responders_victims(tmp_path):
    # A responder walks along y = 0 (truth); its wearable delivered fixes 0.3 m north of it and a victim report 2 m
    # north (bearing 0) of where it stood at t = 6 s, next to the scenario's victim at (6, 2.5).
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "rescue_command", "src"))
    from rescue_command.store import MissionStore
    from rescue_report import command_post
    os.makedirs(tmp_path / "maps")
    s = MissionStore(str(tmp_path / "maps" / "mission.db"))
    pts = [(T0 + i, 0.0, 0.0, None, float(i), 0.3) for i in range(10)]
    victim = dict(t=T0 + 6, lat=0.0, lon=0.0, ele=None, x=6.0, y=0.3, name="civFound",
                  report=dict(victims=[dict(description="trapped", proximity=2, bearing=0)]), extension_xml="")
    tag = dict(victim, name="tag", report=dict(rfids=[dict(ids=["1", "2"], proximity=None, bearing=None)]))
    answer = {"dropped": {"untimed": 0, "outside_area": 1, "too_fast": 2}}
    s.store_batch("b1", "vest", "responder1", b"one", pts[:5], [], answer)
    s.store_batch("b2", "vest", "responder1", b"two", pts[5:], [victim, tag], answer)
    s.close()
    run = readers.Run()
    run.truth["responder1"] = [(T0 + i, float(i), 0.0, 0.0) for i in range(11)]
    scenario = {"victims": [{"id": 4, "x": 6.0, "y": 2.5}, {"id": 5, "x": 40.0, "y": 0.0}]}
    lines, summary = [], {}
    command_post.section(lines, str(tmp_path), scenario, run, T0, summary)
    text = "\n".join(lines)
    assert "| responder1 | 2 | n/a | n/a | 10 | 0 / 2 / 4 | 2 | 1 victim | 0.30 |" in text
    assert "| responder1 | 6 | trapped | (6.0, 2.3) | 4 at (6.0, 2.5) | 0.20 | 0.30 |" in text
    assert summary["command_post"]["responder1"]["track_error_rms_m"] == pytest.approx(0.3)
    assert summary["responder_victim_reports"] == [{"by": "responder1", "error_m": pytest.approx(0.2),
                                                    "responder_error_m": pytest.approx(0.3)}]


def _link(station_graph, perfect_graph, queued=0):
    delivery_to = {"to": {"station": {"produced": 10, "acknowledged": 10 - queued}}, "from": {}}
    bridges = {"zerg1": {"queue depth": str(queued), "disconnects": "2", "delivery": delivery_to},
               "station": {"queue depth": "0", "duplicates (not applied again)": "1",
                           "delivery": {"to": {}, "from": {"zerg1": {"applied": 10 - queued - 1, "live": 6, "late": 3,
                                                                     "max_delay_s": 40.0, "mean_late_delay_s": 20.0}}}}}
    return {"bridges": bridges, "gate": None, "graphs": {"station": station_graph, "perfect_link": perfect_graph},
            "chi2": {"station": 1.0, "perfect_link": 1.0}, "station": "station"}


def test_the_delivery_table_counts_what_is_neither_delivered_nor_queued_as_lost():
    rows = link_delivery.table(_link({}, {}, queued=2))
    assert len(rows) == 1 and rows[0]["agent"] == "zerg1"
    r = rows[0]
    assert (r["produced"], r["delivered"], r["queued_at_end"], r["lost"]) == (10, 7, 2, 1)
    assert (r["live"], r["late"], r["max_delay_s"], r["disconnects"]) == (6, 3, 40.0, 2)


def test_graphs_compare_by_tag_whatever_order_the_observations_came_in():
    a = {"T1": [(0.0, 0.0), (1.0, 0.0)], "T2": [(5.0, 5.0)]}
    b = {"T1": [(1.0, 0.0), (0.0, 0.0)], "T2": [(5.0, 5.3)], "T3": [(9.0, 9.0)]}
    d = link_delivery.graph_difference(_link(a, b))
    assert d["tags"] == 2 and d["observations"] == 3
    assert d["max_distance_m"] == pytest.approx(0.3)  # T1's two orders agree; T2 moved 0.3 m
    assert d["only_perfect_link"] == ["T3"] and d["only_station"] == [] and d["observations_differ"] == []
    assert link_delivery.graph_difference(_link(a, dict(a, T2=[(5.0, 5.0), (5.0, 5.0)])))["observations_differ"] == ["T2"]
    L, summary = [], {}
    link_delivery.section(L, _link(a, a), summary, {"zerg1": 0.5})
    text = "\n".join(L)
    assert "| zerg1 | 50 % | 10 | 9 | 6 | 3 |" in text and "**0.0000 m**" in text
    assert summary["team_link"]["agents"][0]["lost"] == 1


def write_map(path, occupied, free, resolution=0.05, origin=(0.0, 0.0)):
    """A map_server PGM + YAML: occupied cells black, free white, the rest grey (row 0 of the arrays at the lowest y)."""
    from PIL import Image
    img = np.full(occupied.shape, 205, dtype=np.uint8)
    img[free] = 254
    img[occupied] = 0
    Image.fromarray(img[::-1]).save(str(path) + ".pgm")
    with open(str(path) + ".yaml", "w") as f:
        f.write("image: %s.pgm\nresolution: %g\norigin: [%g, %g, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
                "free_thresh: 0.196\n" % (os.path.basename(str(path)), resolution, origin[0], origin[1]))
    return str(path) + ".yaml"


def test_map_quality_counts_walls_within_the_tolerance(tmp_path):
    # A true room: walls on rows 10 and 30 of columns 10..30 (21 cells each), free between them; the grey around it
    # open ground (unknown_is_free), so the true walls are the occupied cells alone.
    occ = np.zeros((40, 40), dtype=bool)
    occ[10, 10:31] = occ[30, 10:31] = True
    free = np.zeros_like(occ)
    free[11:30, 10:31] = True
    truth = write_map(tmp_path / "truth", occ, free)
    # Built: the lower wall one row off (right within one cell), the upper wall three rows off (right only within
    # three), a stray 5-cell wall in the middle (wrong); seen free only in the lower half (rows 10..19), so of the
    # true walls only the lower one was in view.
    b_occ = np.zeros_like(occ)
    b_occ[9, 10:31] = True
    b_occ[27, 10:31] = True
    b_occ[20, 15:20] = True
    b_free = np.zeros_like(occ)
    b_free[10:20, 10:31] = True

    def built(name, o, f):
        # On a raster 2 cells larger each way, its origin moved by as much: the cells land where they were.
        so, sf = np.zeros((44, 44), dtype=bool), np.zeros((44, 44), dtype=bool)
        so[2:42, 2:42], sf[2:42, 2:42] = o, f
        return write_map(tmp_path / name, so, sf, origin=(-0.1, -0.1))
    q = map_quality.map_quality(built("built", b_occ, b_free), truth, tolerance=1, unknown_is_free=True)
    assert q["built_occupied_cells"] == 47
    assert q["precision"] == pytest.approx(21 / 47)
    assert q["true_occupied_seen_cells"] == 21  # the lower wall only
    assert q["recall"] == pytest.approx(1.0)
    q3 = map_quality.map_quality(built("built", b_occ, b_free), truth, tolerance=3, unknown_is_free=True)
    assert q3["precision"] == pytest.approx(42 / 47)
    # Half the lower wall missing: columns 10..19 built, so true columns 10..20 are found within one cell.
    b_occ[9, 20:31] = False
    q = map_quality.map_quality(built("half", b_occ, b_free), truth, tolerance=1, unknown_is_free=True)
    assert q["recall"] == pytest.approx(11 / 21)
    assert q["precision"] == pytest.approx(10 / 36)


def test_map_quality_takes_the_simulators_solid_unknown_cells_as_walls(tmp_path):
    # A laser map's corridor: free rows 11..19 of columns 10..30, its lower wall (row 10) with a gap at columns
    # 19..21, unknown (grey) everywhere else: the simulator's rays stop at the unknown cells, the gap's (row 10) and
    # those beyond the corridor's ends and upper side alike.
    occ = np.zeros((40, 40), dtype=bool)
    occ[10, 10:31] = True
    occ[10, 19:22] = False
    free = np.zeros_like(occ)
    free[11:20, 10:31] = True
    truth = write_map(tmp_path / "truth", occ, free)
    walls = map_quality.true_walls(*map_quality.load_map(truth)[:2])
    assert walls[10, 19:22].all() and walls[20, 10:31].all() and walls[11:20, 9].all()
    assert not walls[5, 5] and not walls[8, 20]  # solid, but no open cell beside it: no laser reaches it
    # Built: the lower wall, gap included (the rays hit the unknown cells there), and the upper side.
    b_occ = np.zeros_like(occ)
    b_occ[10, 10:31] = True
    b_occ[20, 10:31] = True
    b_free = free.copy()
    built = write_map(tmp_path / "built", b_occ, b_free)
    q = map_quality.map_quality(built, truth, tolerance=1)
    assert q["precision"] == pytest.approx(1.0)
    # The true walls ring the corridor: rows 10 and 20 of columns 9..31 (23 each) and the ends, columns 9 and 31 of
    # rows 11..19 (9 each); of the ends only rows 11 and 19 lie within a cell of a built wall.
    assert q["true_occupied_seen_cells"] == 23 + 23 + 18
    assert q["recall"] == pytest.approx((23 + 23 + 4) / 64)
    # Were the map's unknown cells open ground, the true walls would be the 18 occupied cells of row 10 alone: the
    # built gap's middle (column 20) and the upper side would be wrong.
    q_open = map_quality.map_quality(built, truth, tolerance=1, unknown_is_free=True)
    assert q_open["precision"] == pytest.approx(20 / 42)
    assert q_open["true_occupied_seen_cells"] == 18 and q_open["recall"] == pytest.approx(1.0)


def test_loop_closure_errors_are_taken_at_the_keyframes_and_tabled():
    truth = [(0.1 * k, 0.1 * k, 0.0, 0.0) for k in range(101)]  # 1 m/s along x for 10 s
    keyframes = [(1.0 * k, 0.1 * k * 10 + 0.1, 0.0, 0.0) for k in range(1, 10)]  # 0.1 m ahead everywhere
    odometry = [(0.5 * k, 0.05 * k * 10, 0.4, 0.0) for k in range(21)]  # 0.4 m to the side
    corrected = [(0.5 * k, 0.05 * k * 10, 0.0, 0.0) for k in range(9)]  # only to t = 4 s: right on the truth there
    e = metrics.at_keyframes(truth, keyframes, odometry, corrected)
    assert e.shape == (3, 4)  # t = 1..4 s: where the corrected path has a position
    assert np.allclose(e[0], 0.1) and np.allclose(e[1], 0.4) and np.allclose(e[2], 0.0)
    assert metrics.at_keyframes(truth, [(50.0, 0.0, 0.0, 0.0)], odometry) is None
    rows = [{"agent": "zerg1", "type": "zerg", "keyframes": 4, "odometry_rms_m": 0.4, "rfid_slam_rms_m": 0.2,
             "loop_closed_rms_m": 0.1, "errors": np.array([[0.1] * 4, [0.4] * 4, [0.2] * 4])},
            {"agent": "zerg2", "type": "zerg", "keyframes": 2, "odometry_rms_m": 0.4, "rfid_slam_rms_m": 0.1,
             "loop_closed_rms_m": 0.2, "errors": np.array([[0.2] * 2, [0.4] * 2, [0.1] * 2])}]
    L = []
    report.loop_closure_table(L, rows)
    text = "\n".join(L)
    assert "| zerg1 | 4 | 0.400 | 0.200 | 0.100 | -50 % |" in text and "| zerg2 | 2 | 0.400 | 0.100 | 0.200 | +100 % |" in text
    c, lc = math.sqrt((4 * 0.04 + 2 * 0.01) / 6), math.sqrt((4 * 0.01 + 2 * 0.04) / 6)
    assert "| **robots jointly** | 6 | 0.400 | %.3f | %.3f |" % (c, lc) in text


def test_recall_of_hit_walls_counts_only_walls_a_ray_ended_on(tmp_path):
    # The corridor of the test above (lower wall on row 10, its gap's unknown cells solid); rays ended on row 10,
    # columns 12..14 only (cell centres at x = 0.05 * (col + 0.5), y = 0.525).
    occ = np.zeros((40, 40), dtype=bool)
    occ[10, 10:31] = True
    free = np.zeros_like(occ)
    free[11:20, 10:31] = True
    truth = write_map(tmp_path / "truth", occ, free)
    hits = [(0.05 * (c + 0.5), 0.525) for c in (12, 13, 14)]
    b_occ = np.zeros_like(occ)
    b_occ[10, 10:31] = True
    q = map_quality.map_quality(write_map(tmp_path / "built", b_occ, free), truth, tolerance=1, hits=hits)
    assert q["true_walls_hit_cells"] == 5  # columns 11..15: within a cell of a hit
    assert q["recall_of_hit_walls"] == pytest.approx(1.0)
    b_occ[10, 10:14] = False  # built from column 14: true columns 13..15 found within one cell
    q = map_quality.map_quality(write_map(tmp_path / "built2", b_occ, free), truth, tolerance=1, hits=hits)
    assert q["recall_of_hit_walls"] == pytest.approx(3 / 5)
    assert "recall_of_hit_walls" not in map_quality.map_quality(write_map(tmp_path / "built3", b_occ, free), truth)


def test_laser_hits_are_placed_at_the_true_pose_and_mount():
    truth = [(0.0, 1.0, 2.0, math.pi / 2), (1.0, 5.0, 5.0, 0.0)]
    scans = [(0.02, 0.0, 0.1, 5.0, np.array([1.0, np.inf, 5.0, np.nan], dtype=np.float32)),  # one return
             (0.5, 0.0, 0.1, 5.0, np.array([1.0], dtype=np.float32))]  # no truth within 0.1 s: skipped
    pts = metrics.laser_hits(truth, scans, mount=(0.1, 0.0, 0.0))
    assert pts.shape == (1, 2)
    assert pts[0] == pytest.approx((1.0, 3.1))  # laser at (1, 2.1) facing +y, 1 m ahead


def test_bringup_checks_are_read_from_the_diagnostics_and_tabled(tmp_path):
    # zerg1's first check found its scan missing, the next all present; lurker1 never got its tilt joint.
    import rosbag
    import rospy
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

    def status(agent, level, message, values, t):
        a = DiagnosticArray()
        a.header.stamp = rospy.Time.from_sec(t)
        a.status = [DiagnosticStatus(level=level, name="%s: bring-up check" % agent, message=message, hardware_id=agent,
                                     values=[KeyValue(key=k, value=v) for k, v in values]),
                    DiagnosticStatus(level=2, name="/zerg1/mcu: mcu", message="not a bring-up check")]
        return a

    path = str(tmp_path / "d.bag")
    with rosbag.Bag(path, "w") as bag:
        for m in (status("zerg1", 2, "1 of 3 missing, stale or slow", [("topic scan", "missing no publisher"), ("topic odom", "ok 10 Hz")], 105.0),
                  status("zerg1", 0, "all 3 present", [("topic scan", "ok 10 Hz"), ("topic odom", "ok 10 Hz")], 115.0),
                  status("lurker1", 2, "1 of 3 missing, stale or slow", [("joint laser_tilt_joint", "missing not on joint_states")], 106.0)):
            bag.write("/diagnostics", m, m.header.stamp)
    b = readers.bringup_status(path)
    assert set(b) == {"zerg1", "lurker1"}
    assert [c[1] for c in b["zerg1"]] == [2, 0] and b["zerg1"][1][3] == {}
    assert b["lurker1"][0][3] == {"joint laser_tilt_joint": "missing not on joint_states"}
    lines, summary = [], {}
    report.bringup_section(lines, b, 100.0, 200.0, summary)
    text = "\n".join(lines)
    assert "| zerg1 | 2 | 15.0 | 0 | ok: all 3 present | — |" in text
    assert "| lurker1 | 1 | never | 0 | error: 1 of 3 missing, stale or slow | joint laser_tilt_joint (missing) |" in text
    assert summary["bringup"]["zerg1"] == {"checks": 2, "first_ok_s": 15.0, "relapses": 0, "last_level": 0}
    # Checks after the mission's end (the simulator gone) are left out.
    lines, summary = [], {}
    report.bringup_section(lines, b, 100.0, 110.0, summary)
    assert "| zerg1 | 1 | never | 0 | error: 1 of 3 missing" in "\n".join(lines)
