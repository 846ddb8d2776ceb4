#!/usr/bin/python3
"""Loads a mop report in headless Chromium, as a person would open it, and checks what they see.

usage: browser_check.py REPORT_HTML SCREENSHOT_PNG [--chromium PATH] [--timeout S]

Fails (exit 1, one line per problem) on: any console error or uncaught exception, any resource
that failed to load (Network.loadingFailed), any <img> that is not decoded (naturalWidth 0),
any link to a local file that does not exist, any in-page link (#id) without its target, a
figure count different from report.json's. Keeps a full-page screenshot. Talks to Chromium
through the DevTools protocol (Debian's chromium and python3-websocket; nothing downloaded).
"""

import argparse
import base64
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request

import websocket  # Debian python3-websocket


class Page:
    def __init__(self, ws_url, timeout):
        self.ws = websocket.create_connection(ws_url, timeout=timeout)
        self.next_id = 0
        self.events = []

    def call(self, method, **params):
        self.next_id += 1
        my_id = self.next_id
        self.ws.send(json.dumps({"id": my_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == my_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    def wait_event(self, method, timeout):
        end = time.time() + timeout
        for e in self.events:
            if e["method"] == method:
                return e
        while time.time() < end:
            msg = json.loads(self.ws.recv())
            if "method" in msg:
                self.events.append(msg)
                if msg["method"] == method:
                    return msg
        raise TimeoutError(f"no {method} within {timeout} s")

    def evaluate(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True,
                      awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"evaluate failed: {r['exceptionDetails']}")
        return r["result"].get("value")


def start_chromium(chromium, profile, timeout):
    cmd = [chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
           "--no-default-browser-check", "--disable-extensions", "--disable-background-networking",
           "--disable-component-update", "--disable-sync", "--metrics-recording-only",
           "--remote-debugging-port=0", f"--user-data-dir={profile}", "about:blank"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    end = time.time() + timeout
    lines = []
    while time.time() < end:
        line = proc.stderr.readline()
        if not line:
            if proc.poll() is not None:
                break
            continue
        lines.append(line)
        m = re.search(r"DevTools listening on (ws://[^\s]+)", line)
        if m:
            return proc, m.group(1)
    proc.kill()
    raise RuntimeError(f"{chromium} did not start its DevTools endpoint:\n" + "".join(lines))


def page_ws_url(browser_ws):
    port = urllib.parse.urlparse(browser_ws).port
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as r:
        targets = json.load(r)
    for t in targets:
        if t.get("type") == "page":
            return t["webSocketDebuggerUrl"]
    raise RuntimeError("chromium has no page target")


CHECK_JS = r"""
(() => {
  const imgs = Array.from(document.images).map(i => ({src: i.getAttribute('src'),
      url: i.currentSrc || i.src, complete: i.complete, w: i.naturalWidth, h: i.naturalHeight}));
  const links = Array.from(document.querySelectorAll('a[href]')).map(a => ({
      href: a.getAttribute('href'), url: a.href}));
  const ids = Array.from(document.querySelectorAll('[id]')).map(e => e.id);
  return {imgs, links, ids, title: document.title,
          width: document.documentElement.scrollWidth,
          height: document.documentElement.scrollHeight};
})()
"""


def check(report, screenshot, chromium, timeout):
    problems = []
    report = report.resolve()
    url = report.as_uri()
    profile = tempfile.mkdtemp(prefix="mop-chromium-")
    proc = None
    try:
        proc, browser_ws = start_chromium(chromium, profile, timeout)
        page = Page(page_ws_url(browser_ws), timeout)
        for domain in ("Page", "Runtime", "Log", "Network"):
            page.call(f"{domain}.enable")
        page.call("Page.navigate", url=url)
        page.wait_event("Page.loadEventFired", timeout)
        # Images decode asynchronously after the load event in some cases: wait for all.
        page.evaluate("Promise.all(Array.from(document.images).map(i => i.decode()"
                      ".catch(() => null)))")
        info = page.evaluate(CHECK_JS)
        # Console output and failed loads seen so far (the page has no scripts of its own).
        time.sleep(0.5)
        page.call("Runtime.evaluate", expression="1")
        for e in page.events:
            m, p = e["method"], e.get("params", {})
            if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                args = " ".join(str(a.get("value", a.get("description", ""))) for a in p["args"])
                problems.append(f"console {p['type']}: {args}")
            elif m == "Runtime.exceptionThrown":
                d = p.get("exceptionDetails", {})
                problems.append(f"uncaught exception: {d.get('text')} "
                                f"{d.get('exception', {}).get('description', '')}")
            elif m == "Log.entryAdded" and p["entry"].get("level") == "error":
                entry = p["entry"]
                problems.append(f"console error ({entry.get('source')}): {entry.get('text')} "
                                f"{entry.get('url', '')}")
            elif m == "Network.loadingFailed" and not p.get("canceled"):
                problems.append(f"failed to load: {p.get('errorText')} (request {p.get('requestId')})")
        base = report.parent
        for img in info["imgs"]:
            if not img["complete"] or img["w"] == 0 or img["h"] == 0:
                problems.append(f"image not shown: {img['src']}")
        ids = set(info["ids"])
        for link in info["links"]:
            href = link["href"]
            parsed = urllib.parse.urlparse(link["url"])
            if href.startswith("#"):
                if href[1:] and href[1:] not in ids:
                    problems.append(f"broken in-page link: {href}")
            elif parsed.scheme == "file":
                target = pathlib.Path(urllib.parse.unquote(parsed.path))
                if not target.exists():
                    problems.append(f"broken link: {href} ({target} does not exist)")
            elif parsed.scheme not in ("http", "https", "mailto"):
                problems.append(f"link of unexpected scheme: {href}")
        # The index sits beside the page, or in the report folder its figures are linked into
        # (a page such as mop demo's DIR/report.html beside DIR/report/).
        index = base / "report.json"
        for i in info["imgs"]:
            src = i["src"] or ""
            at = src.find("figures/")
            if not index.exists() and at >= 0:
                folder = base / urllib.parse.unquote(src[:at])  # src as written: relative
                if (folder / "report.json").exists():
                    index = folder / "report.json"
        if index.exists():
            j = json.loads(index.read_text())
            n = sum(len(s.get("figures", [])) for s in j.get("sections", []))
            shown = sum(1 for i in info["imgs"] if i["w"] > 0 and "figures/" in (i["src"] or ""))
            if shown != n:
                problems.append(f"report.json lists {n} figures, the page shows {shown}")
        else:
            problems.append(f"{index}: missing")
        # Full-page screenshot.
        w = max(800, int(info["width"]))
        h = min(max(600, int(info["height"])), 16000)
        page.call("Emulation.setDeviceMetricsOverride", width=w, height=h, deviceScaleFactor=1,
                  mobile=False)
        shot = page.call("Page.captureScreenshot", format="png", captureBeyondViewport=True)
        screenshot.parent.mkdir(parents=True, exist_ok=True)
        tmp = screenshot.with_name(screenshot.name + ".tmp")
        tmp.write_bytes(base64.b64decode(shot["data"]))
        os.replace(tmp, screenshot)
        print(f"{report}: title '{info['title']}', {len(info['imgs'])} images, "
              f"{len(info['links'])} links, page {w}x{info['height']} px; "
              f"screenshot {screenshot}")
    finally:
        if proc is not None:
            proc.kill()
            proc.wait()
        shutil.rmtree(profile, ignore_errors=True)
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("report", type=pathlib.Path)
    ap.add_argument("screenshot", type=pathlib.Path)
    ap.add_argument("--chromium", default="/usr/bin/chromium")
    ap.add_argument("--timeout", type=float, default=60)
    a = ap.parse_args()
    if not a.report.is_file():
        print(f"{a.report}: no such file", file=sys.stderr)
        return 1
    if not shutil.which(a.chromium):
        print(f"{a.chromium}: no such executable (install Debian's chromium: scripts/setup.sh)",
              file=sys.stderr)
        return 1
    problems = check(a.report, a.screenshot, a.chromium, a.timeout)
    for p in problems:
        print(f"{a.report}: {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
