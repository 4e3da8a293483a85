#!/usr/bin/env python3
"""rostest node of status_page.test, in a real browser (Debian's chromium + chromedriver, headless, through
python3-selenium): the page loads and goes live; a victim posted through the GPX protocol by responder1's wearable
appears in the page's list and as a red cross on its map (a pixel check at the cross) within 2 s of the registry
publishing it; a Confirm without a commander's token is refused (401) and changes nothing; with the token it reaches
the victim registry over ROS (its VictimList says CONFIRMED) and the mission store (a row of victim_reviews); the
cross turns green."""
import os
import sqlite3
import tempfile
import threading
import time
import unittest

import rospy
import rostest
import yaml
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

from rescue_command.geo import MapFrame
from rescue_command.wearable import Wearable, WearableOptions, gpx_document, victim_found
from nav_msgs.msg import OccupancyGrid
from rescue_msgs.msg import VictimList


def browser():
    o = webdriver.ChromeOptions()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,900",
              "--user-data-dir=" + tempfile.mkdtemp()):
        o.add_argument(a)
    o.binary_location = "/usr/bin/chromium"
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def pixel(driver, x, y):
    """The canvas's RGBA at the map point (x, y) m."""
    return driver.execute_script(
        "const p = toCanvas(arguments[0], arguments[1]);"
        "return Array.from(document.getElementById('map').getContext('2d')"
        ".getImageData(Math.round(p[0]), Math.round(p[1]), 1, 1).data);", x, y)


class StatusPage(unittest.TestCase):
    def test_the_page_in_a_browser(self):
        with open(rospy.get_param("~team_file")) as f:
            frame = MapFrame.from_origin(yaml.safe_load(f)["geo_origin"])
        with open(rospy.get_param("~devices_file")) as f:
            cred = yaml.safe_load(f)
        token = [d for d in cred["devices"] if d["agent"] == "responder1"][0]["token"]
        commander = cred["commanders"][0]["token"]
        lists, lock = [], threading.Lock()
        rospy.Subscriber("/station/victims", VictimList, lambda m: (lock.acquire(), lists.append(m), lock.release()))
        deadline = time.time() + 30
        while not rospy.has_param("/station/command_post/url") and time.time() < deadline:
            time.sleep(0.1)
        url = rospy.get_param("/station/command_post/url")
        # The station's global grid: 40 x 30 cells of 0.5 m from (10, 8); the west half free, the east half unknown
        # (-1), one occupied cell at (25.25, 15.25).
        grid = OccupancyGrid()
        grid.header.frame_id = "map"
        grid.info.resolution, grid.info.width, grid.info.height = 0.5, 40, 30
        grid.info.origin.position.x, grid.info.origin.position.y = 10.0, 8.0
        grid.info.origin.orientation.w = 1.0
        cells = [0 if c < 20 else -1 for r in range(30) for c in range(40)]
        cells[14 * 40 + 30] = 100
        grid.data = cells
        grid_pub = rospy.Publisher("/station/global_grid", OccupancyGrid, queue_size=1, latch=True)
        grid_pub.publish(grid)
        # The station republishes its grid as it grows, faster than a page may load it: keep it coming.
        stop_grid = threading.Event()

        def republish():
            while not stop_grid.wait(0.2):
                grid.header.seq += 1
                grid_pub.publish(grid)
        threading.Thread(target=republish, daemon=True).start()
        d = browser()
        try:
            d.get(url + "/")
            self.assertEqual(d.title, "Rescue command post")
            deadline = time.time() + 10
            while time.time() < deadline and d.find_element(By.ID, "connection").text != "live":
                time.sleep(0.1)
            self.assertEqual(d.find_element(By.ID, "connection").text, "live")
            rows = d.find_elements(By.CSS_SELECTOR, "#team tbody tr")
            self.assertEqual(len(rows), 5)  # the demo scenario's team
            deadline = time.time() + 10
            while time.time() < deadline and not d.execute_script(
                    "return !!(window.rescueStatus && window.rescueStatus.map && mapImage && mapImage.naturalWidth)"):
                time.sleep(0.1)
            time.sleep(0.5)
            self.assertEqual(d.execute_script("return window.rescueStatus.map.width"), 40)
            self.assertEqual(pixel(d, 12.0, 12.0)[:3], [255, 255, 255], "a free cell is not white")
            self.assertEqual(pixel(d, 28.0, 20.0)[:3], [200, 200, 200], "an unknown cell is not grey")
            self.assertLess(pixel(d, 25.25, 15.25)[0], 60, "the occupied cell is not dark")
            # responder1 walks north from its entry at (18.72, 12.08) and reports a victim 2 m east (bearing 90).
            t0 = time.time() - 10.0
            pts = [(t0 + i, *frame.to_wgs84(18.72, 12.08 + 0.8 * i), None) for i in range(6)]
            lat, lon = frame.to_wgs84(18.72, 16.08)
            w = Wearable(WearableOptions(server=url, token=token, device="vest-responder1",
                                         queue=os.path.join(tempfile.mkdtemp(), "q.db")), log=rospy.loginfo)
            w.enqueue(gpx_document("responder1", pts, [victim_found(t0 + 5, lat, lon, "responder1", proximity=2,
                                                                    bearing=90, description="trapped")]))
            self.assertTrue(w.flush(deadline=time.time() + 10))
            # The registry publishes it (one detection, from the responder); the page shows it within 2 s of that.
            deadline = time.time() + 10
            while time.time() < deadline:
                with lock:
                    if lists and lists[-1].victims:
                        break
                time.sleep(0.05)
            with lock:
                self.assertTrue(lists and lists[-1].victims, "the registry did not take the responder's report")
                v = lists[-1].victims[0]
            published = time.time()
            vid = v.id
            item = None
            while time.time() < published + 2.0 and item is None:
                found = d.find_elements(By.ID, "victim-%d" % vid)
                item = found[0] if found else None
                time.sleep(0.05)
            self.assertIsNotNone(item, "the victim was not on the page within 2 s")
            self.assertIn("responder1", item.text)
            # The page updates its lists in place: the item under the commander's pointer stays the same element while
            # status events arrive (the grid is republished every 0.2 s), so a click on it is never lost.
            updated = d.find_element(By.ID, "updated").text
            deadline = time.time() + 5
            while time.time() < deadline and d.find_element(By.ID, "updated").text == updated:
                time.sleep(0.1)
            time.sleep(1.0)
            self.assertTrue(item.is_displayed())  # a StaleElementReferenceException if it had been rebuilt
            self.assertAlmostEqual(v.position.point.x, 20.72, delta=0.05)  # 2 m east of the waypoint
            self.assertAlmostEqual(v.position.point.y, 16.08, delta=0.05)
            st = d.execute_script("return window.rescueStatus.victims[0];")
            r, g, b, _ = pixel(d, st["x"], st["y"])
            self.assertTrue(r > 180 and g < 80 and b < 80, "no red cross where the victim is: " + str([r, g, b]))
            # Unauthenticated: refused, nothing changes.
            item.find_element(By.CSS_SELECTOR, "button.confirm").click()
            deadline = time.time() + 5
            msg = d.find_element(By.ID, "review-message")
            while time.time() < deadline and "refused" not in msg.text:
                time.sleep(0.05)
            self.assertIn("refused (401)", msg.text)
            time.sleep(0.5)
            with lock:
                self.assertEqual(lists[-1].victims[0].state, 0)
            # The commander's token: the registry confirms it, the store has the review, the cross turns green.
            d.find_element(By.ID, "token").send_keys(commander)
            d.find_element(By.CSS_SELECTOR, "#victim-%d button.confirm" % vid).click()
            deadline = time.time() + 10
            while time.time() < deadline and "confirmed" not in msg.text:
                time.sleep(0.05)
            self.assertIn("confirmed", msg.text, msg.text)
            deadline = time.time() + 5
            while time.time() < deadline:
                with lock:
                    if lists[-1].victims[0].state == 1:
                        break
                time.sleep(0.05)
            with lock:
                self.assertEqual(lists[-1].victims[0].state, 1, "the registry did not confirm it")
            db = sqlite3.connect(rospy.get_param("~database"))
            self.assertEqual(db.execute("SELECT state FROM victim_reviews WHERE victim_id=?", (vid,)).fetchall(),
                             [(1,)])
            db.close()
            deadline = time.time() + 3
            while time.time() < deadline:
                r, g, b, _ = pixel(d, st["x"], st["y"])
                if g > 120 and r < 100:
                    break
                time.sleep(0.1)
            self.assertTrue(g > 120 and r < 100, "the cross did not turn green: " + str([r, g, b]))
            shot = rospy.get_param("~screenshot", "")
            if shot:
                d.save_screenshot(shot)
        finally:
            stop_grid.set()
            d.quit()


if __name__ == "__main__":
    rospy.init_node("status_page_test")
    rostest.rosrun("rescue_command", "status_page", StatusPage)
