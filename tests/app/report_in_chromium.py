#!/usr/bin/env python3
"""The report of `neumann compare` opened in headless Chromium: every <img> has loaded
(naturalWidth > 0), the page's script ran, and the convergence plot has a drawn curve for every
integrator. A copy with one image's data URI broken must be caught, so the check is shown to
fail when the page is wrong.

Usage: report_in_chromium.py NEUMANN SCENE
Exits 77 (ctest's skip) when no chromium is installed, unless NEU_REQUIRE_CHROMIUM=1, which makes
that a failure (tools/bootstrap.sh test installs chromium and sets it).
"""
import html
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

INTEGRATORS = ["path", "light"]

# Appended to a copy of the report: once the page has loaded, writes what the browser itself
# says about its images and the plot into the DOM, for --dump-dom to show.
CHECK = """
<script>
window.addEventListener('load', async () => {
  const imgs = [...document.images];
  await Promise.all(imgs.map(i => i.decode().catch(() => null)));
  const ok = i => i.complete && i.naturalWidth > 0 && i.naturalHeight > 0;
  const result = {
    images: imgs.length,
    loaded: imgs.filter(ok).length,
    broken: imgs.filter(i => !ok(i)).map(i => i.alt),
    ready: document.body.dataset.ready || '',
    curves: [...document.querySelectorAll('#plot path.curve')].map(p => ({
      name: p.dataset.name, length: p.getTotalLength(), width: p.getBBox().width })),
  };
  const pre = document.createElement('pre');
  pre.id = 'test-result';
  pre.textContent = JSON.stringify(result);
  document.body.appendChild(pre);
});
</script>
"""


def chromium():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return None


def inspect(browser, page, profile, attempts=3):
    """What the injected check reports for the page, as a dict. On a busy machine --dump-dom can
    come before the check's asynchronous load handler has written its result; then it is asked
    again (a page that loads with broken images still writes a result, so this hides no failure)."""
    for attempt in range(attempts):
        out = subprocess.run(
            [browser, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
             "--user-data-dir=" + profile, "--virtual-time-budget=20000", "--dump-dom", "file://" + page],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120, text=True)
        m = re.search(r'<pre id="test-result">(.*?)</pre>', out.stdout, re.S)
        if m:
            return json.loads(html.unescape(m.group(1)))
    sys.exit(f"FAIL: the check did not run in {page} in {attempts} attempts (chromium exit {out.returncode})\n"
             f"{out.stderr[-2000:]}")


def main():
    neumann, scene = sys.argv[1], sys.argv[2]
    browser = chromium()
    if not browser:
        if os.environ.get("NEU_REQUIRE_CHROMIUM") == "1":
            sys.exit("FAIL: chromium is not installed, and NEU_REQUIRE_CHROMIUM=1 demands it")
        print("SKIP: chromium is not installed (apt-get install chromium)")
        return 77
    with tempfile.TemporaryDirectory() as tmp:
        report = os.path.join(tmp, "report.html")
        subprocess.run([neumann, "compare", scene, "--integrators", ",".join(INTEGRATORS), "--time", "0.3",
                        "--ref-factor", "1", "--resolution", "32x24", "-o", report, "-q"], check=True)
        with open(report, encoding="utf-8") as f:
            text = f.read()
        checked = text.replace("</body>", CHECK + "</body>")
        good = os.path.join(tmp, "good.html")
        with open(good, "w", encoding="utf-8") as f:
            f.write(checked)
        r = inspect(browser, good, os.path.join(tmp, "profile"))
        print("report:", json.dumps(r))
        failures = []
        expected_images = 2 + (1 + len(INTEGRATORS)) + 2 * len(INTEGRATORS)
        if r["images"] != expected_images:
            failures.append(f"{r['images']} images, expected {expected_images}")
        if r["loaded"] != r["images"]:
            failures.append(f"images not loaded: {r['broken']}")
        if r["ready"] != "1":
            failures.append("the page's script did not finish (no data-ready)")
        drawn = {c["name"] for c in r["curves"] if c["length"] > 0 and c["width"] > 0}
        if drawn != set(INTEGRATORS):
            failures.append(f"curves drawn for {sorted(drawn)}, expected {INTEGRATORS}")

        # The negative control: one image's data broken, which the check must see.
        broken_text = re.sub(r'(<img class="error"[^>]*src="data:image/png;base64,)', r"\1AAAA", checked, count=1)
        assert broken_text != checked
        broken = os.path.join(tmp, "broken.html")
        with open(broken, "w", encoding="utf-8") as f:
            f.write(broken_text)
        b = inspect(browser, broken, os.path.join(tmp, "profile"))
        print("broken copy:", json.dumps({k: b[k] for k in ("images", "loaded", "broken")}))
        if b["loaded"] != b["images"] - 1:
            failures.append(f"a broken data URI went unnoticed: {b['loaded']} of {b['images']} loaded")
        if failures:
            print("FAIL:\n  " + "\n  ".join(failures))
            return 1
    print("PASS: every image loaded and every curve was drawn; the broken copy was caught")
    return 0


if __name__ == "__main__":
    sys.exit(main())
