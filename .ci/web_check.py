#!/usr/bin/env python3
"""Opens the browser build (web/dist, made by web/build.sh) in headless Chromium on WebGL2
(SwiftShader), served from localhost, and checks what a student would see:

- the workspace starts (no console error) and its screenshot is not blank;
- every golden case (each technique on its check models at 0°, 45° and 80°) renders on
  WebGL2; the pictures are written to OUT/<id>_<model>_<view>.png for `relieflab goldens
  --compare OUT --web`, which holds them to the native goldens by FLIP;
- a fragment shader edited with a syntax error shows the error with its file, stage and
  line, keeps the last good program, and the view keeps drawing; a good edit compiles.

Usage: web_check.py DIST OUT
Exits 1 naming each failure.
"""
import base64
import functools
import http.server
import json
import os
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from browser import Chromium, keep_screenshot, png_non_background  # noqa: E402

# WebGL2 on SwiftShader, Chromium's CPU rasteriser (this machine has no GPU).
WEBGL = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"]


# The WebGL2 renderer the page gets.
RENDERER = """
const g = document.createElement("canvas").getContext("webgl2");
if (!g) return "no WebGL2";
const i = g.getExtension("WEBGL_debug_renderer_info");
return i ? g.getParameter(i.UNMASKED_RENDERER_WEBGL) : g.getParameter(g.RENDERER);
"""


def serve(folder):
    """A localhost server for `folder` on a free port, in a thread: (server, url)."""
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

        def handle(self):
            try:
                super().handle()
            except ConnectionError:  # the browser closed a connection it did not need
                pass

    handler = functools.partial(Quiet, directory=folder)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{server.server_address[1]}/"


def state(c):
    text = c.run("return window.relieflab ? window.relieflab.state() : null;")
    return json.loads(text) if text else None


def wait(c, what, test, seconds=180):
    """Polls the app's state until `test(state)`; fails naming `what`."""
    end = time.time() + seconds
    s = None
    while time.time() < end:
        s = state(c)
        if s and s.get("failed"):
            raise RuntimeError(f"the workspace did not start: {s['failed']}")
        if s and test(s):
            return s
        time.sleep(0.25)
    raise RuntimeError(f"timed out waiting for {what} (state: {s})")


def screenshot(c, path, what, failures):
    """The page's screenshot, kept at `path` (a blank one is a failure naming `what`)."""
    shot = c.screenshot()
    keep_screenshot(shot, path, f"web: {what}", failures)
    return shot


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    dist, out = os.path.abspath(sys.argv[1]), sys.argv[2]
    os.makedirs(out, exist_ok=True)
    failures = []
    server, url = serve(dist)
    try:
        with Chromium(WEBGL, window=(1280, 720)) as c:
            started = time.time()
            c.call("POST", "/url", {"url": url})
            s = wait(c, "the workspace's first frames", lambda s: s["ready"] and s["frames"] >= 3)
            print(f"web: started in {time.time() - started:.1f} s on {c.run(RENDERER)}, technique {s['technique']}")
            if s["error"]:
                failures.append(f"the workspace starts with an error: {s['error']}")
            screenshot(c, os.path.join(out, "workspace.png"), "the workspace", failures)

            # A | B side by side, and a debug view in both, drawn.
            for request, picture in [({"split": "pom"}, "workspace-split.png"),
                                     ({"view": "steps"}, "workspace-steps.png")]:
                frames = state(c)["frames"]
                c.run("window.relieflab.request(arguments[0]);", json.dumps(request))
                s = wait(c, f"the request {request}", lambda s: s["frames"] > frames)
                if s["error"]:
                    failures.append(f"{request}: {s['error']}")
                time.sleep(0.5)
                shot = screenshot(c, os.path.join(out, picture), str(request), failures)
                # The 3D view is right of the panel (300 of 1280 pixels): A and B, each not blank.
                halves = [png_non_background(shot, 0.25, 0.6), png_non_background(shot, 0.65, 1.0)]
                print(f"web: {request} drawn, A and B {halves[0]:.0%} and {halves[1]:.0%} not background "
                      f"({out}/{picture})")
                if min(halves) < 0.2:
                    failures.append(f"{request}: a panel of the split view is blank ({halves})")
            c.run("window.relieflab.request(arguments[0]);", json.dumps({"view": "color"}))
            # The ray inspector at a pixel of both panels: each shader's fetches, plotted.
            c.run("window.relieflab.request(arguments[0]);", json.dumps({"inspect": "200,150"}))
            for _ in range(3):
                c.run("window.relieflab.request(arguments[0]);", json.dumps({"frame": ""}))
                time.sleep(0.3)
            s = wait(c, "the inspector's rays", lambda s: len(s["inspected"]) == 2)
            print(f"web: the inspector at 200,150: {s['inspected']} fetches (A relief, B pom)")
            if min(s["inspected"]) < 2:
                failures.append(f"the inspector found too few fetches: {s['inspected']}")
            screenshot(c, os.path.join(out, "workspace-inspect.png"), "the inspector", failures)
            c.run("window.relieflab.request(arguments[0]);", json.dumps({"split": ""}))

            # Every golden case on WebGL2.
            cases = c.run("return window.relieflab.cases();")
            t0 = time.time()
            for name in cases:
                try:
                    data = c.run("return window.relieflab.render_case(arguments[0]);", name)
                except Exception as e:  # the page threw: the message says why
                    failures.append(f"{name}: {e}")
                    continue
                with open(os.path.join(out, name + ".png"), "wb") as f:
                    f.write(base64.b64decode(data.split(",", 1)[1]))
            print(f"web: {len(cases)} golden cases rendered in {time.time() - t0:.1f} s into {out}/")

            # The shader editor: a syntax error is shown at its line; the last good program draws.
            good = s["fragment"]
            lines = good.split("\n")
            at = next(k for k, l in enumerate(lines) if l.strip().startswith("void main"))
            broken = "\n".join(lines[:at + 1] + ["    this is not GLSL;"] + lines[at + 1:])
            c.run("window.relieflab.request(arguments[0]);", json.dumps({"edit": broken}))
            s = wait(c, "the broken edit", lambda s: s["edited"] is not None)
            line = at + 2
            error = s["error"] or ""
            print(f"web: a broken edit at line {line} shows: {error.splitlines()[0] if error else '(nothing)'}")
            if s["edited"]:
                failures.append("a fragment shader with a syntax error compiled")
            if f":{line}" not in error and f"line {line}" not in error:
                failures.append(f"the error does not name line {line}: {error[:300]}")
            if "fragment" not in error:
                failures.append(f"the error does not name the stage: {error[:300]}")
            if s["fragment"] != good:
                failures.append("the program drawing after a broken edit is not the last good one")
            frames = s["frames"]
            for _ in range(3):
                c.run("window.relieflab.request(arguments[0]);", json.dumps({"frame": ""}))
                time.sleep(0.3)
            s = wait(c, "frames after the broken edit", lambda s: s["frames"] > frames + 2)
            screenshot(c, os.path.join(out, "workspace-error.png"), "the view after the broken edit", failures)
            c.run("window.relieflab.request(arguments[0]);", json.dumps({"edit": good + "\n// edited\n"}))
            s = wait(c, "the good edit", lambda s: s["edited"] is not None)
            if not s["edited"] or s["error"]:
                failures.append(f"a good edit did not compile: {s['error']}")
            errors = [e for e in c.console_errors()]
            if errors:
                failures.append(f"console errors: {errors[:5]}")
    except Exception as e:
        failures.append(str(e))
    finally:
        server.shutdown()
    for f in failures:
        print("FAIL " + f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
