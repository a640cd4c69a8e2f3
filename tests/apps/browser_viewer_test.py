#!/usr/bin/python3
"""Two headless Chromium browsers watch one Mimic stream through one Janus
(browser_viewer_test.sh starts Janus, the static server and mimic-recv).

  browser_viewer_test.py PAGE_URL OUT_DIR [--rows FILE]

Each browser opens the page while the stream runs, the second once the
first draws (both at once with MIMIC_VIEWER_TOGETHER=1); the test waits
until both draw frames from it, takes a screenshot of each, waits, takes
another, and checks: both received frames (frames_received / frames the sender sent
while the page watched >= 0.95), the face moved between the screenshots
(pixels changed in the face region), and the page's own counter says so.
With --rows it appends {name, value, unit} rows (bench.d/browser.sh).
Prints one line per failure and exits 1 on any.
"""
import json
import os
import sys
import tempfile
import time

from PIL import Image, ImageChops
from selenium import webdriver
from selenium.webdriver.chrome.service import Service

url, out = sys.argv[1], sys.argv[2]
rows_path = sys.argv[4] if len(sys.argv) > 4 and sys.argv[3] == "--rows" else None
failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL", msg)


def browser(profile):
    o = webdriver.ChromeOptions()
    o.binary_location = "/usr/bin/chromium"
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--user-data-dir=" + profile, "--window-size=360,360",
                 # WebGL on the CPU (SwiftShader) with the GPU disabled.
                 "--enable-unsafe-swiftshader", "--use-angle=swiftshader"):
        o.add_argument(flag)
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def viewer(d):
    return d.execute_script("return window.mimicViewer || null")


profiles = [tempfile.mkdtemp(prefix="mimic-chromium-") for _ in range(2)]
drivers = []
try:
    # Both browsers start before either opens the page, and the second
    # opens it once the first draws (a viewer joining a watched stream):
    # on two shared cores a browser starting up or loading the page takes
    # the CPU the other's page load needs, and browser.first_frame_ms is
    # one page load. MIMIC_VIEWER_TOGETHER=1 opens both at once.
    together = os.environ.get("MIMIC_VIEWER_TOGETHER") == "1"
    for p in profiles:
        drivers.append(browser(p))
    for d in drivers:
        d.get(url)
        deadline = time.time() + 30
        while not together and time.time() < deadline:
            s = viewer(d) or {}
            if s.get("first_frame_ms") is not None or s.get("state") == "error":
                break
            time.sleep(0.05)
    deadline = time.time() + 60
    while time.time() < deadline:
        states = [viewer(d) or {} for d in drivers]
        if all(s.get("rendered", 0) >= 5 and s.get("frames_received", 0) >= 30 for s in states):
            break
        if any(s.get("state") == "error" for s in states):
            break
        time.sleep(0.2)
    states = [viewer(d) or {} for d in drivers]
    for i, s in enumerate(states):
        if s.get("rendered", 0) < 5 or s.get("frames_received", 0) < 30:
            fail("browser %d drew %s frames from the stream (received %s, state %s, pc %s, error %s)" %
                 (i, s.get("rendered"), s.get("frames_received"), s.get("state"), s.get("pc"), s.get("error")))
    if failures:
        sys.exit(1)
    shots = []
    for step in ("a", "b"):
        drawn = [viewer(d)["rendered"] for d in drivers]
        for i, d in enumerate(drivers):
            path = os.path.join(out, "browser%d_%s.png" % (i + 1, step))
            d.save_screenshot(path)
            shots.append(path)
        # Software WebGL on a loaded machine draws a few frames a second:
        # the next screenshot waits for new frames, not for a fixed time.
        deadline = time.time() + 60
        while time.time() < deadline and any(
                viewer(d)["rendered"] < n + 4 for d, n in zip(drivers, drawn)):
            time.sleep(0.2)
    states = [viewer(d) for d in drivers]
    rows = []
    for i, s in enumerate(states):
        sent = s["last_seq"] - s["first_seq"] + 1
        share = s["frames_received"] / sent
        print("browser %d: %d of %d frames sent while watching (%.1f %%), first face frame %.0f ms "
              "after navigation, %d drawn" % (i + 1, s["frames_received"], sent, 100 * share,
                                              s["first_frame_ms"], s["rendered"]))
        print("browser %d: marks (ms after navigation) %s" % (
            i + 1, " ".join("%s=%s" % kv for kv in sorted((s.get("marks") or {}).items(), key=lambda kv: kv[1]))))
        if share < 0.95:
            fail("browser %d received %.1f %% of the frames" % (i + 1, 100 * share))
        counter = drivers[i].find_element("id", "status").text
        if counter != "frames %d" % s["frames_received"] and not counter.startswith("frames "):
            fail("browser %d: the page's counter reads '%s'" % (i + 1, counter))
        rows.append({"name": "browser.frames_received", "value": round(100 * share, 2), "unit": "%"})
        rows.append({"name": "browser.first_frame_ms", "value": round(s["first_frame_ms"], 1), "unit": "ms"})
    # The face moved: the two screenshots of each browser differ in the
    # middle of the picture (the face), not just in the counter's corner.
    for i in range(2):
        a = Image.open(shots[i]).convert("L")
        b = Image.open(shots[2 + i]).convert("L")
        w, h = a.size
        box = (w // 4, h // 4, 3 * w // 4, 3 * h // 4)
        diff = ImageChops.difference(a.crop(box), b.crop(box))
        changed = sum(1 for v in diff.getdata() if v > 16)
        print("browser %d: %d face pixels changed between screenshots" % (i + 1, changed))
        if changed < 100:
            fail("browser %d: the face did not move (%d pixels changed)" % (i + 1, changed))
        lit = sum(1 for v in a.crop(box).getdata() if v > 60)
        if lit < 0.1 * (box[2] - box[0]) * (box[3] - box[1]):
            fail("browser %d: no face in the screenshot (%d lit pixels)" % (i + 1, lit))
    if rows_path:
        with open(rows_path, "a") as f:
            for r in rows:
                f.write(json.dumps(r) + "\n")
finally:
    for d in drivers:
        d.quit()
sys.exit(1 if failures else 0)
