#!/usr/bin/env python3
"""The live preview (`neumann render --serve`) driven from headless Chromium through ChromeDriver's
WebDriver protocol (plain HTTP, so nothing beyond Python's standard library is needed):

1. bad requests (an unknown path, a bad exposure, GET on /stop, an oversized body, bytes that are
   not HTTP) get 4xx answers and do not disturb the render;
2. the page shows the image, and a newer image replaces it as passes finish; the exposure slider
   reloads it;
3. the page's stop button ends the render: neumann exits 0 and writes an output that is, bit for
   bit, a render of as many samples per pixel without the preview;
4. negative control: the same page served by a stand-in whose image never changes must fail the
   "image updates" check, so that check can fail.

Usage: preview_in_chromium.py NEUMANN SCENE
Exits 77 (ctest's skip) when chromium or chromedriver is missing, unless NEU_REQUIRE_CHROMIUM=1.
"""
import http.client
import http.server
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

TARGET_SPP = 1000000


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class WebDriver:
    """The few WebDriver commands the test needs (W3C protocol over HTTP)."""

    def __init__(self, chromedriver, chromium, profile):
        self.port = free_port()
        self.proc = subprocess.Popen([chromedriver, f"--port={self.port}"], stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        self.base = f"http://127.0.0.1:{self.port}"
        deadline = time.time() + 30
        while True:
            try:
                if self.call("GET", "/status")["value"]["ready"]:
                    break
            except OSError:
                pass
            if time.time() > deadline:
                raise RuntimeError("chromedriver did not start")
            time.sleep(0.2)
        caps = {"capabilities": {"alwaysMatch": {"goog:chromeOptions": {
            "binary": chromium,
            "args": ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     "--user-data-dir=" + profile]}}}}
        self.session = self.call("POST", "/session", caps)["value"]["sessionId"]

    def call(self, method, path, body=None):
        data = json.dumps(body).encode() if body is not None else None
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=60) as r:
            return json.loads(r.read().decode())

    def cmd(self, method, path, body=None):
        return self.call(method, f"/session/{self.session}{path}", body)["value"]

    def open(self, url):
        self.cmd("POST", "/url", {"url": url})

    def script(self, js):
        return self.cmd("POST", "/execute/sync", {"script": js, "args": []})

    def click(self, css):
        element = self.cmd("POST", "/element", {"using": "css selector", "value": css})
        eid = next(iter(element.values()))
        self.cmd("POST", f"/element/{eid}/click", {})

    def close(self):
        try:
            self.call("DELETE", f"/session/{self.session}")
        except Exception:
            pass
        self.proc.terminate()
        self.proc.wait(timeout=10)


PAGE_STATE = """
const img = document.getElementById('image');
return {version: Number(document.body.dataset.imageVersion), loaded: Number(document.body.dataset.imagesLoaded),
        state: document.body.dataset.state, spp: Number(document.body.dataset.spp || 0),
        width: img.naturalWidth, src: img.getAttribute('src') || ''};
"""


def wait_for(driver, predicate, timeout):
    """Polls the page's state until predicate(state) holds; the last state and whether it held."""
    deadline = time.time() + timeout
    while True:
        state = driver.script(PAGE_STATE)
        if predicate(state):
            return state, True
        if time.time() > deadline:
            return state, False
        time.sleep(0.2)


def sees_image_update(driver, url, timeout):
    """The check of step 2: an image is shown, then a newer one replaces it."""
    driver.open(url)
    first, ok = wait_for(driver, lambda s: s["loaded"] >= 1 and s["width"] > 0, timeout)
    if not ok:
        return False, first
    later, ok = wait_for(driver, lambda s: s["version"] > first["version"] and s["loaded"] > first["loaded"], timeout)
    return ok, later


def request(port, method, path, body=None):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    c.request(method, path, body=body)
    r = c.getresponse()
    data = r.read()
    c.close()
    return r.status, data


def raw(port, data):
    with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
        s.sendall(data)
        try:
            return s.recv(200)
        except socket.timeout:
            return b""


class StandIn(http.server.BaseHTTPRequestHandler):
    """Serves the preview's page with an image that never changes (the negative control)."""
    page = b""
    png = b""

    def do_GET(self):
        if self.path == "/":
            body, kind = self.page, "text/html"
        elif self.path.startswith("/status"):
            body, kind = json.dumps({"state": "rendering", "scene": "stand-in", "integrator": "none", "output": "",
                                     "width": 1, "height": 1, "spp": 1, "target_spp": 0, "fraction": 0.5,
                                     "elapsed_s": 1, "eta_s": 1, "samples_per_second": 1, "status": "",
                                     "image_version": 1}).encode(), "application/json"
        elif self.path.startswith("/image.png"):
            body, kind = self.png, "image/png"
        else:
            self.send_error(404)
            return
        self.send_response(200)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, *args):
        pass


def main():
    neumann, scene = sys.argv[1], sys.argv[2]
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    chromedriver = shutil.which("chromedriver")
    if not chromium or not chromedriver:
        if os.environ.get("NEU_REQUIRE_CHROMIUM") == "1":
            sys.exit("FAIL: chromium and chromedriver must be installed (NEU_REQUIRE_CHROMIUM=1)")
        print("SKIP: chromium or chromedriver is not installed (apt-get install chromium chromium-driver)")
        return 77
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out.pfm")
        common = [scene, "--resolution", "96x72", "--threads", "2", "--seed", "7", "--integrator", "path",
                  "--sampler", "independent"]
        proc = subprocess.Popen([neumann, "render", *common, "-o", out, "--spp", str(TARGET_SPP),
                                 "--serve", "127.0.0.1:0"], stderr=subprocess.PIPE, text=True)
        lines = []
        url_found = threading.Event()

        def drain():
            for line in proc.stderr:
                lines.append(line)
                if "live preview at" in line:
                    url_found.set()
        threading.Thread(target=drain, daemon=True).start()
        driver = None
        try:
            if not url_found.wait(60):
                sys.exit("FAIL: neumann did not say where the preview is:\n" + "".join(lines))
            url = re.search(r"live preview at (\S+)", "".join(lines)).group(1)
            port = int(re.search(r":(\d+)/$", url).group(1))

            # 1. Bad requests: 4xx, and the render goes on.
            checks = [("GET", "/no-such-page", None, 404), ("GET", "/image.png?exposure=abc", None, 400),
                      ("GET", "/image.png?exposure=1e9", None, 400), ("GET", "/stop", None, 405),
                      ("POST", "/stop", b"x" * 100000, 413), ("DELETE", "/stop", None, 405)]
            for method, path, body, want in checks:
                got, _ = request(port, method, path, body)
                if got != want:
                    failures.append(f"{method} {path}: HTTP {got}, expected {want}")
            reply = raw(port, b"\x00\xff not http at all\r\n\r\n")
            if not re.match(rb"HTTP/1\.[01] 4\d\d", reply):
                failures.append(f"bytes that are not HTTP: answered {reply[:40]!r}, expected a 4xx")
            raw(port, b"GET / HTTP/1.1\r\nHost: x\r\n")  # an unfinished request, then the socket closes
            status = json.loads(request(port, "GET", "/status")[1])
            if status["state"] != "rendering":
                failures.append(f"after the bad requests the state is {status['state']!r}, not 'rendering'")

            # 2. The page shows the image and a newer one replaces it.
            driver = WebDriver(chromedriver, chromium, os.path.join(tmp, "profile"))
            ok, state = sees_image_update(driver, url, 60)
            if not ok:
                failures.append(f"the page did not show a newer image: {state}")
            if state["width"] != 96:
                failures.append(f"the image shown is {state['width']} pixels wide, not 96")
            before = state["loaded"]
            driver.script("const e = document.getElementById('exposure'); e.value = '2';"
                          "e.dispatchEvent(new Event('input'));")
            state, ok = wait_for(driver, lambda s: "exposure=2" in s["src"] and s["loaded"] > before, 30)
            if not ok:
                failures.append(f"moving the exposure slider loaded no new image: {state}")
            page = request(port, "GET", "/")[1]
            png = request(port, "GET", "/image.png")[1]

            # 3. Stop: exit 0 and an output equal to a render of as many samples.
            driver.click("#stop")
            rc = proc.wait(timeout=120)
            log = "".join(lines)
            m = re.search(r"stopped from the live preview at (\d+) spp", log)
            if rc != 0 or not m:
                failures.append(f"after stop: exit {rc}, log:\n{log}")
            else:
                spp = int(m.group(1))
                if not 0 < spp < TARGET_SPP:
                    failures.append(f"stopped at {spp} spp")
                ref = os.path.join(tmp, "ref.pfm")
                subprocess.run([neumann, "render", *common, "-o", ref, "--spp", str(spp), "--quiet"], check=True)
                with open(out, "rb") as a, open(ref, "rb") as b:
                    if a.read() != b.read():
                        failures.append(f"the stopped render's output differs from a {spp} spp render")
                print(f"stopped at {spp} spp; output identical to a {spp} spp render without the preview")

            # 4. Negative control: an image that never changes fails the check.
            StandIn.page, StandIn.png = page, png
            server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), StandIn)
            threading.Thread(target=server.serve_forever, daemon=True).start()
            ok, state = sees_image_update(driver, f"http://127.0.0.1:{server.server_address[1]}/", 5)
            server.shutdown()
            if ok:
                failures.append(f"negative control: an image that never changes passed the update check: {state}")
        finally:
            if driver:
                driver.close()
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    if failures:
        sys.exit("FAIL:\n  " + "\n  ".join(failures))
    print("ok: bad requests answered 4xx, the image updated, stop wrote the output, and the negative control failed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
