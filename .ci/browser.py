"""What the browser checks share: chromedriver's WebDriver HTTP interface from the standard
library, headless Chromium started with the flags this machine needs, and a PNG's share of
pixels that are not its background."""
import base64
import json
import socket
import struct
import subprocess
import tempfile
import time
import urllib.error
import urllib.request
import zlib

# Chromium on a machine with a closed network and no GPU: no background connections, a
# fresh profile each time.
FLAGS = ["--headless=new", "--no-sandbox", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]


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
    try:
        with urllib.request.urlopen(req, timeout=600) as r:
            return json.loads(r.read().decode())["value"]
    except urllib.error.HTTPError as e:
        # WebDriver says what went wrong in the body: a script's exception, a timeout.
        try:
            value = json.loads(e.read().decode())["value"]
            message = f"{value.get('error')}: {value.get('message', '')}".split("\n")[0]
        except Exception:
            message = str(e)
        raise RuntimeError(f"WebDriver {method} {path.split('/')[-1]}: {message[:400]}") from None


def png_non_background(png, left=0.0, right=1.0):
    """The share of pixels of a PNG (8-bit RGB or RGBA) that differ from its most common colour,
    in the columns from `left` to `right` (shares of the width)."""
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
        for x in range(int(left * w) * bpp, int(right * w) * bpp, bpp * 7):
            key = bytes(line[x:x + 3])
            counts[key] = counts.get(key, 0) + 1
        prev = line
    total = sum(counts.values())
    return 1.0 - max(counts.values()) / total if total else 0.0



def keep_screenshot(png, path, what, failures, least=0.2):
    """Writes a screenshot to `path`; one with less than `least` of it not background is a
    failure naming `what`."""
    with open(path, "wb") as f:
        f.write(png)
    share = png_non_background(png)
    print(f"{what}: {path}, {len(png)} bytes, {share:.0%} of it not background")
    if share < least:
        failures.append(f"{what}: the screenshot is blank ({share:.1%} not background)")


class Chromium:
    """A chromedriver and one headless Chromium session: `with Chromium(args) as c:`,
    then `c.call(method, path, body)` on the session (path after /session/<id>)."""

    def __init__(self, args, window=(1280, 900)):
        self.args = FLAGS + list(args) + [f"--window-size={window[0]},{window[1]}"]

    def __enter__(self):
        port = free_port()
        self.driver = subprocess.Popen(["chromedriver", f"--port={port}"], stdout=subprocess.DEVNULL,
                                       stderr=subprocess.DEVNULL)
        self.base = f"http://127.0.0.1:{port}"
        for _ in range(100):
            try:
                call(self.base, "GET", "/status")
                break
            except Exception:
                time.sleep(0.1)
        profile = tempfile.mkdtemp(prefix="relieflab-chromium-")
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:loggingPrefs": {"browser": "ALL"},
            "goog:chromeOptions": {"binary": "/usr/bin/chromium",
                                   "args": self.args + [f"--user-data-dir={profile}"]},
        }}}
        self.session = call(self.base, "POST", "/session", caps)["sessionId"]
        self.call("POST", "/timeouts", {"script": 600000, "pageLoad": 240000})
        return self

    def call(self, method, path, body=None):
        return call(self.base, method, f"/session/{self.session}{path}", body)

    def run(self, script, *args):
        """The value of a synchronous script (`return ...`)."""
        return self.call("POST", "/execute/sync", {"script": script, "args": list(args)})

    def console_errors(self):
        logs = self.call("POST", "/se/log", {"type": "browser"})
        return [l["message"] for l in logs if l.get("level") == "SEVERE"]

    def screenshot(self):
        """The viewport as PNG bytes."""
        return base64.b64decode(self.call("GET", "/screenshot"))

    def __exit__(self, *exc):
        try:
            call(self.base, "DELETE", f"/session/{self.session}")
        except Exception:
            pass
        self.driver.terminate()
        return False
