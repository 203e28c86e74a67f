#!/usr/bin/env python3
"""Loads HTML pages in headless Chromium and fails when a page logs a console error (a script error or a
resource that does not load) or links to something that does not resolve.

    python3 tests/browser/check_pages.py PAGE.html [PAGE.html ...]

For each page, Chromium (Debian's `chromium`, headless) loads it with its console logged to stderr and
dumps the DOM it built; the checks are:
- no console message at all (the pages have no scripts: a message is an error, e.g. "Uncaught ...");
- every `href` and `src` of the dumped DOM resolves: a relative path or a file:// URL names an existing
  file, a `#fragment` names an element id of its target page, `data:` URIs are inline; anything else
  (http, https, ...) is reported: the pages must be self-contained.
Exit status 0 when every page passes, 1 otherwise (each failure is printed), 2 when Chromium is missing.
Only the standard library is used.
"""

import html.parser
import os
import re
import shutil
import subprocess
import sys
import tempfile
import urllib.parse


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


class Links(html.parser.HTMLParser):
    """Collects every href/src and every id of a page."""

    def __init__(self):
        super().__init__()
        self.links = []
        self.ids = set()

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if value is None:
                continue
            if name in ("href", "src", "xlink:href"):
                self.links.append((tag, value))
            if name == "id":
                self.ids.add(value)


def parse(text):
    p = Links()
    p.feed(text)
    return p


def load(browser, page, profile):
    """The DOM Chromium built and its console lines."""
    url = "file://" + urllib.parse.quote(os.path.abspath(page))
    cmd = [
        browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
        "--user-data-dir=" + profile, "--enable-logging=stderr", "--v=0",
        "--virtual-time-budget=3000", "--dump-dom", url,
    ]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    return r.returncode, r.stdout, r.stderr


# Chromium's log lines of the page's console: `[...:INFO:CONSOLE:12] "message", source: URL (12)`
# (`CONSOLE(12)]` in older builds). The pages have no scripts, so any console message is a problem.
CONSOLE = re.compile(r":(INFO|WARNING|ERROR|VERBOSE\d*):CONSOLE[:(](\d+)\)?\] \"(.*)\", source: (.*)")


def console_problems(stderr):
    out = []
    for line in stderr.splitlines():
        m = CONSOLE.search(line)
        if m:
            out.append(f"console: {m.group(3)} ({m.group(4)})")
        elif "Failed to load resource" in line or "Uncaught" in line:
            out.append("console: " + line.strip())
    return out


def link_problems(page, dom, ids_of):
    out = []
    base = os.path.dirname(os.path.abspath(page))
    for tag, link in parse(dom).links:
        parts = urllib.parse.urlsplit(link)
        if parts.scheme == "data":
            continue
        if parts.scheme not in ("", "file"):
            out.append(f"<{tag}> links outside the page's files: {link}")
            continue
        path = urllib.parse.unquote(parts.path)
        target = os.path.abspath(page) if path == "" else (
            path if os.path.isabs(path) else os.path.normpath(os.path.join(base, path)))
        if not os.path.exists(target):
            out.append(f"<{tag}> {link}: no such file {target}")
            continue
        if parts.fragment and target.endswith((".html", ".htm", ".svg")):
            if parts.fragment not in ids_of(target):
                out.append(f"<{tag}> {link}: no element with id `{parts.fragment}` in {target}")
    return out


def main(pages):
    browser = chromium()
    if browser is None:
        print("chromium is not installed (Debian: apt-get install -y chromium)", file=sys.stderr)
        return 2
    cache = {}

    def ids_of(path):
        if path not in cache:
            with open(path, encoding="utf-8", errors="replace") as f:
                cache[path] = parse(f.read()).ids
        return cache[path]

    failed = 0
    for page in pages:
        if not os.path.isfile(page):
            print(f"FAIL {page}: no such file")
            failed += 1
            continue
        with tempfile.TemporaryDirectory() as profile:
            code, dom, stderr = load(browser, page, profile)
        problems = []
        if code != 0 or "<html" not in dom.lower():
            problems.append(f"chromium exited {code} without a DOM: {stderr.strip()[-400:]}")
        problems += console_problems(stderr)
        problems += link_problems(page, dom, ids_of)
        links = len(parse(dom).links)
        if problems:
            failed += 1
            print(f"FAIL {page}")
            for p in problems:
                print("  " + p)
        else:
            print(f"ok   {page} ({links} links resolve, no console message)")
    return 1 if failed else 0


if __name__ == "__main__":
    if len(sys.argv) < 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1:]))
