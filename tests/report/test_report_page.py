"""The page of `vtolkit report` in a real browser (Debian's chromium, driven by chromedriver through
python3-selenium), with the network disabled: it loads with no console error and asks for nothing
but file: and data: URLs; every number it shows is the one in summary.json (read independently
here); and two screenshots of the replay at different times differ and show the vehicle.

Two small campaigns are run first (the PVTOL of Table 3.1 and the 6DOF of Table 5.1, a few runs of
a shortened horizon), so the 2D canvas replay and the 3D WebGL one (three.js) are both checked.
"""

from __future__ import annotations

import io
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tests" / "cli"))
from cli_support import run_cli  # noqa: E402

CHROMIUM = shutil.which("chromium")
CHROMEDRIVER = shutil.which("chromedriver")


@pytest.fixture(scope="module", autouse=True)
def chromium_present():
    if not CHROMIUM or not CHROMEDRIVER:
        pytest.fail("chromium and chromedriver are needed (Debian's chromium, chromium-driver: scripts/install-deps.sh)")


def campaign(tmp: Path, name: str, campaign_file: str, *sets: str) -> Path:
    out = tmp / name
    args = ["mc", REPO / campaign_file, "--output-dir", out, "--threads", "2"]
    for s in sets:
        args += ["--set", s]
    r = run_cli(*args, timeout=120)
    assert r.returncode == 0, r.stderr
    return out


def report(source: Path, html: Path, *extra: str) -> Path:
    r = run_cli("report", source, "-o", html, *extra, timeout=120)
    assert r.returncode == 0, r.stderr
    assert html.is_file()
    return html


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("report")
    pvtol = campaign(tmp, "pvtol", "scenarios/thesis/table3_1.yaml", "runs=6",
                     "set.simulation.duration=12")
    vtol6 = campaign(tmp, "vtol6", "scenarios/chapter5/table5_1.yaml", "runs=2",
                     "set.simulation.duration=10", "set.simulation.rtol=1e-7", "set.simulation.atol=1e-7")
    return {
        "pvtol": (pvtol, report(pvtol, tmp / "pvtol.html", "--replay", "0,5")),
        "vtol6": (vtol6, report(vtol6, tmp / "vtol6.html", "--replay", "0,1")),
    }


@pytest.fixture(scope="module")
def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--window-size=1280,1000",
              # WebGL without a GPU: ANGLE on SwiftShader
              "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
              # no network: every request goes to a proxy that is not there
              "--proxy-server=http://127.0.0.1:9", "--proxy-bypass-list=<-loopback>",
              "--no-first-run", "--disable-background-networking", "--disable-component-update"):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
    driver.set_page_load_timeout(30)
    driver.execute_cdp_cmd("Network.enable", {})
    driver.execute_cdp_cmd("Network.emulateNetworkConditions", {
        "offline": True, "latency": 0, "downloadThroughput": -1, "uploadThroughput": -1})
    yield driver
    driver.quit()


def load(driver, html: Path):
    driver.get_log("browser")  # drop what an earlier page logged
    driver.get_log("performance")
    driver.get(html.as_uri())
    from selenium.webdriver.support.ui import WebDriverWait
    WebDriverWait(driver, 20).until(lambda d: d.execute_script("return document.body.dataset.ready === '1'"))
    errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    assert errors == [], errors
    urls = []
    for e in driver.get_log("performance"):
        m = json.loads(e["message"])["message"]
        if m["method"] == "Network.requestWillBeSent":
            urls.append(m["params"]["request"]["url"])
    assert urls, "the performance log recorded no request at all (not even the page)"
    external = [u for u in urls if not u.startswith(("file:", "data:"))]
    assert external == [], external


def png_pixels(png: bytes) -> np.ndarray:
    from PIL import Image
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def replay_screenshot(driver, t: float) -> np.ndarray:
    driver.execute_script("window.vtolkitReport.seek(arguments[0])", t)
    return png_pixels(driver.find_element("id", "replay-view").screenshot_as_png)


def lookup(statistics: dict, key: str):
    node = statistics
    for part in key.split("/"):
        node = node[int(part)] if isinstance(node, list) else node[part]
    return node


def check_numbers(browser, directory: Path):
    """Every number of the summary and paired tables is the one in summary.json, and every
    statistic of summary.json is shown."""
    summary = json.loads((directory / "summary.json").read_text())
    stats = summary["statistics"]
    shown = browser.execute_script(
        "return [...document.querySelectorAll('#summary-table .num, .pair-table .num')]"
        ".map(e => [e.dataset.key, e.dataset.value, e.textContent])")
    keys = set()
    for key, value, text in shown:
        expected = lookup(stats, key)
        keys.add(key)
        if expected is None:
            assert text == "-", key
            continue
        assert float(value) == expected, key
        # shown with 4 significant digits
        assert math.isclose(float(text), expected, rel_tol=5e-4, abs_tol=1e-300), (key, text, expected)
    for c in stats["controllers"]:
        for m in summary["campaign"]["metrics"]:
            for k in ("mean", "median", "sd", "min", "max", "n"):
                assert f"controllers/{c}/metrics/{m}/{k}" in keys
            for k in ("mean_ci95", "median_ci95"):
                assert {f"controllers/{c}/metrics/{m}/{k}/0", f"controllers/{c}/metrics/{m}/{k}/1"} <= keys
    for i, p in enumerate(stats["pairs"]):
        for m in p["metrics"]:
            for k in ("b_win_percent", "b_wins", "a_wins", "sign_test_p", "mean_difference"):
                assert f"pairs/{i}/metrics/{m}/{k}" in keys
            for k in ("b_win_percent_ci95", "mean_difference_ci95"):
                assert {f"pairs/{i}/metrics/{m}/{k}/0", f"pairs/{i}/metrics/{m}/{k}/1"} <= keys
    rows = browser.execute_script(
        "return [...document.querySelectorAll('#status-table tr')].slice(1).map(r => [...r.cells].map(c => c.textContent))")
    assert {c: dict(kv.split(" ") for kv in counts.split(", ")) for c, counts in rows} == \
        {c: {k: str(int(v)) for k, v in s["status"].items()} for c, s in stats["controllers"].items()}
    assert browser.execute_script("return document.querySelectorAll('.hist svg').length") == \
        len(summary["campaign"]["metrics"])


def drawn(img: np.ndarray, other: np.ndarray | None = None) -> int:
    """Pixels away from the white background, or (with `other`) different from `other`."""
    ref = np.array([255, 255, 255]) if other is None else other
    return int((np.abs(img - ref).max(axis=2) > 30).sum())


def check_replay(browser, which: str):
    """Two screenshots at different replay times differ and show the vehicle (the pixels that
    change when the vehicle alone is hidden); play moves the time, pause stops it."""
    t0, t1 = browser.execute_script("return window.vtolkitReport.range()")
    crop = (slice(34, -26), slice(None)) if which == "pvtol" else (slice(None), slice(None))  # 2D: no text lines
    early = replay_screenshot(browser, t0 + 0.05 * (t1 - t0))[crop]
    late = replay_screenshot(browser, t0 + 0.5 * (t1 - t0))[crop]
    browser.execute_script("window.vtolkitReport.showVehicle(false)")
    bare = png_pixels(browser.find_element("id", "replay-view").screenshot_as_png)[crop]
    browser.execute_script("window.vtolkitReport.showVehicle(true)")
    assert early.shape[0] > 250 and early.shape == late.shape == bare.shape
    for img in (early, late):
        assert drawn(img) > 2000, drawn(img)  # the path, the reference, the vehicle
    assert drawn(late, bare) > 150, drawn(late, bare)  # the vehicle
    assert drawn(early, late) > 100, drawn(early, late)  # it moved
    browser.execute_script("window.vtolkitReport.seek(arguments[0]); window.vtolkitReport.play()", t0)
    time.sleep(0.5)
    t_play = browser.execute_script("window.vtolkitReport.pause(); return window.vtolkitReport.time()")
    assert t_play > t0
    time.sleep(0.2)
    assert browser.execute_script("return window.vtolkitReport.time()") == t_play


def check_selector(browser):
    """Each replayed run can be chosen and drawn, with no console error; its re-run agreed with
    runs.csv."""
    n = browser.execute_script("return window.vtolkitReport.replays")
    assert n >= 2
    for i in range(n):
        browser.execute_script("window.vtolkitReport.choose(arguments[0])", i)
        assert "Re-run metrics equal runs.csv" in browser.execute_script(
            "return document.getElementById('replay-info').textContent")
    assert [e for e in browser.get_log("browser") if e["level"] == "SEVERE"] == []


@pytest.mark.parametrize("which", ["pvtol", "vtol6"])
def test_page_in_chromium(browser, pages, which):
    directory, html = pages[which]
    load(browser, html)  # no console error, no request but file: and data:
    check_numbers(browser, directory)
    check_replay(browser, which)
    check_selector(browser)


@pytest.mark.parametrize("which", ["pvtol", "vtol6"])
def test_the_file_names_no_external_url(pages, which):
    text = pages[which][1].read_text()
    # the only URL-like strings allowed are XML namespace names (never fetched)
    urls = set(re.findall(r"\b(?:https?|ftp|wss?)://[^\s\"'<>)]+", text))
    assert urls <= {"http://www.w3.org/2000/svg"}, urls
    three_b64 = re.search(r'"three":"data:text/javascript;base64,([A-Za-z0-9+/=]+)"', text)
    if which == "vtol6":
        import base64
        three = base64.b64decode(three_b64.group(1)).decode()
        assert set(re.findall(r"\bhttps?://[^\s\"'<>)]+", three)) <= {"http://www.w3.org/1999/xhtml"}
        pinned = json.loads((REPO / "web" / "package-lock.json").read_text())["packages"]["node_modules/three"]["version"]
        assert f'const t="{pinned.split(".")[1]}"' in three[:2000]  # REVISION of the pinned three.js
    else:
        assert three_b64 is None  # a 2D-only page carries no three.js
    assert not re.search(r"<(script|link|img|iframe)[^>]+(src|href)=", text)
