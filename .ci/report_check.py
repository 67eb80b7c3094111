#!/usr/bin/env python3
"""Opens `relieflab report`'s page in headless Chromium (through chromedriver's WebDriver
HTTP interface: the standard library only) and checks what a reader would see:

- no console errors;
- every image decoded (natural size > 0);
- every <math> element laid out with a non-zero size;
- every internal link (href="#...") resolving to an element with that id;
- no http(s):// resource (src, href, url(...));
- a full-page screenshot that is not blank (written beside the page).

Usage: report_check.py REPORT.html SCREENSHOT.png
Exits 1 naming each failure.
"""
import base64
import json
import os
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.request
import zlib

CHECKS = r"""
const done = arguments[arguments.length - 1];
(async () => {
  const imgs = Array.from(document.images);
  await Promise.all(imgs.map(i => i.decode().catch(() => null)));
  const broken = imgs.filter(i => !(i.complete && i.naturalWidth > 0 && i.naturalHeight > 0))
                     .map(i => i.alt || i.src.slice(0, 40));
  const maths = Array.from(document.getElementsByTagName('math'));
  const flat = maths.filter(m => { const r = m.getBoundingClientRect(); return !(r.width > 0 && r.height > 0); })
                    .map(m => m.textContent.slice(0, 40));
  const links = Array.from(document.querySelectorAll('a[href^="#"]'));
  const dangling = links.map(a => a.getAttribute('href').slice(1))
                        .filter(id => !document.getElementById(decodeURIComponent(id)));
  const remote = [];
  for (const e of document.querySelectorAll('[src],[href]')) {
    const v = e.getAttribute('src') || e.getAttribute('href') || '';
    if (/^https?:\/\//i.test(v)) remote.push(v.slice(0, 60));
  }
  const html = document.documentElement.outerHTML;
  if (/url\(\s*['"]?https?:/i.test(html)) remote.push('a CSS url(http...)');
  done({images: imgs.length, broken, maths: maths.length, flat, links: links.length, dangling, remote,
        height: document.documentElement.scrollHeight, width: document.documentElement.scrollWidth,
        techniques: document.querySelectorAll('article.technique').length});
})();
"""


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def call(base, method, path, body=None):
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(base + path, data=data, method=method,
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=300) as r:
        return json.loads(r.read().decode())["value"]


def png_non_background(png):
    """The share of pixels of a PNG (8-bit RGB or RGBA) that differ from its most common colour."""
    pos, idat, w = 8, b"", 0
    while pos < len(png):
        n = struct.unpack(">I", png[pos:pos + 4])[0]
        kind, chunk = png[pos + 4:pos + 8], png[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", chunk[:10])
        elif kind == b"IDAT":
            idat += chunk
    bpp = 4 if ctype == 6 else 3
    raw = zlib.decompress(idat)
    stride = w * bpp
    prev = bytearray(stride)
    counts = {}
    i = 0
    for _ in range(h):
        f = raw[i]
        i += 1
        line = bytearray(raw[i:i + stride])
        i += stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        for x in range(0, stride, bpp * 7):
            key = bytes(line[x:x + 3])
            counts[key] = counts.get(key, 0) + 1
        prev = line
    total = sum(counts.values())
    return 1.0 - max(counts.values()) / total if total else 0.0


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    page, shot = os.path.abspath(sys.argv[1]), sys.argv[2]
    port = free_port()
    driver = subprocess.Popen(["chromedriver", f"--port={port}"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    base = f"http://127.0.0.1:{port}"
    failures = []
    try:
        for _ in range(100):
            try:
                call(base, "GET", "/status")
                break
            except Exception:
                time.sleep(0.1)
        profile = tempfile.mkdtemp(prefix="report-chromium-")
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:loggingPrefs": {"browser": "ALL"},
            "goog:chromeOptions": {"binary": "/usr/bin/chromium", "args": [
                "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic",
                "--no-first-run", "--disable-background-networking", "--disable-component-update",
                "--disable-sync", "--window-size=1280,900", f"--user-data-dir={profile}"]},
        }}}
        session = call(base, "POST", "/session", caps)["sessionId"]
        s = f"/session/{session}"
        call(base, "POST", s + "/timeouts", {"script": 240000, "pageLoad": 240000})
        call(base, "POST", s + "/url", {"url": "file://" + page})
        r = call(base, "POST", s + "/execute/async", {"script": CHECKS, "args": []})
        print(f"report: {r['techniques']} techniques, {r['images']} images, {r['maths']} equations, "
              f"{r['links']} internal links, {r['width']}x{r['height']} px")
        if r["broken"]:
            failures.append(f"{len(r['broken'])} images did not decode: {r['broken'][:5]}")
        if r["maths"] == 0:
            failures.append("no <math> element")
        if r["flat"]:
            failures.append(f"{len(r['flat'])} <math> elements have no size: {r['flat'][:5]}")
        if r["dangling"]:
            failures.append(f"links to missing anchors: {sorted(set(r['dangling']))[:10]}")
        if r["remote"]:
            failures.append(f"remote resources: {r['remote'][:5]}")
        logs = call(base, "POST", s + "/se/log", {"type": "browser"})
        errors = [l["message"] for l in logs if l.get("level") == "SEVERE"]
        if errors:
            failures.append(f"console errors: {errors[:5]}")
        # The whole page, at a quarter of its size (a tall page).
        height = min(int(r["height"]), 60000)
        cdp = {"cmd": "Page.captureScreenshot", "params": {
            "format": "png", "captureBeyondViewport": True,
            "clip": {"x": 0, "y": 0, "width": int(r["width"]), "height": height, "scale": 0.25}}}
        png = base64.b64decode(call(base, "POST", s + "/goog/cdp/execute", cdp)["data"])
        with open(shot, "wb") as f:
            f.write(png)
        share = png_non_background(png)
        print(f"screenshot {shot}: {len(png)} bytes, {share:.0%} of it not background")
        if share < 0.05:
            failures.append(f"the screenshot is blank ({share:.1%} not background)")
        call(base, "DELETE", s)
    finally:
        driver.terminate()
    for f in failures:
        print("FAIL " + f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
