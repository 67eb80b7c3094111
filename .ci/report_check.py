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
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from browser import Chromium, keep_screenshot  # noqa: E402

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


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    page, shot = os.path.abspath(sys.argv[1]), sys.argv[2]
    failures = []
    with Chromium(["--disable-gpu"]) as c:
        c.call("POST", "/url", {"url": "file://" + page})
        r = c.call("POST", "/execute/async", {"script": CHECKS, "args": []})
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
        errors = c.console_errors()
        if errors:
            failures.append(f"console errors: {errors[:5]}")
        # The whole page, at a quarter of its size (a tall page).
        height = min(int(r["height"]), 60000)
        cdp = {"cmd": "Page.captureScreenshot", "params": {
            "format": "png", "captureBeyondViewport": True,
            "clip": {"x": 0, "y": 0, "width": int(r["width"]), "height": height, "scale": 0.25}}}
        png = base64.b64decode(c.call("POST", "/goog/cdp/execute", cdp)["data"])
        keep_screenshot(png, shot, "report: screenshot", failures, least=0.05)
    for f in failures:
        print("FAIL " + f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
