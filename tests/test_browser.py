"""The built documentation site and a ``reproduce --quick`` report, opened in a real browser.

Debian's Chromium (``apt-get install -y chromium``, at /usr/bin/chromium), driven by
Playwright. Each page is served over HTTP from 127.0.0.1 and checked for three things:
every image loads (``naturalWidth > 0``), every internal link resolves (the file exists
and so does its ``#fragment``), and nothing goes to the browser console as an error (nor
fails to load). The site check follows every internal link from the index page, so every
page of the site is opened.

Skipped when Chromium is absent; ``.ci/run`` installs it, so CI runs these tests.
"""

from __future__ import annotations

import functools
import html.parser
import os
import re
import subprocess
import sys
import threading
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import unquote, urldefrag, urljoin, urlsplit

import pytest

CHROMIUM = Path("/usr/bin/chromium")
ROOT = Path(__file__).resolve().parent.parent
#: Where ``.ci/run`` (and the README's docs command) build the site.
SITE = Path(os.environ.get("CRANKFILM_DOCS_HTML", ROOT / "docs" / "_build" / "html"))
#: Chromium's flags on a closed network: without the background-networking ones its
#: connections are refused.
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]

pytestmark = [
    pytest.mark.browser,
    pytest.mark.slow,
    pytest.mark.skipif(not CHROMIUM.exists(), reason=f"Chromium is not installed at {CHROMIUM} "
                       "(apt-get install -y chromium); .ci/run installs it"),
]

# Make every image load now, then report each one's size.
_IMAGES_JS = """async () => {
  const imgs = Array.from(document.images);
  for (const i of imgs) { i.loading = 'eager'; }
  await Promise.all(imgs.map(i => i.decode().catch(() => null)));
  return imgs.map(i => [i.currentSrc || i.src, i.naturalWidth]);
}"""


class _Anchors(html.parser.HTMLParser):
    """The ``href``s of ``<a>`` elements, the ``src`` and ``srcset`` files of ``<img>``
    elements, and every ``id`` (and ``<a name>``) of a page."""

    def __init__(self) -> None:
        super().__init__()
        self.hrefs: list[str] = []
        self.images: list[str] = []
        self.ids: set[str] = set()

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "a" and a.get("href"):
            self.hrefs.append(a["href"])
        if tag == "img":
            self.images += [a["src"]] if a.get("src") else []
            self.images += [c.split()[0] for c in (a.get("srcset") or "").split(",") if c.strip()]
        for key in ("id", "name") if tag == "a" else ("id",):
            if a.get(key):
                self.ids.add(a[key])


@functools.cache
def _parse(path: Path) -> _Anchors:
    p = _Anchors()
    p.feed(path.read_text(encoding="utf-8", errors="replace"))
    return p


class _Quiet(SimpleHTTPRequestHandler):
    """Serves the directory; ``/favicon.ico``, which Chromium asks for by itself when a page
    names no icon, is 204 No Content unless the directory has one."""

    def do_GET(self):
        if self.path == "/favicon.ico" and not Path(self.directory, "favicon.ico").exists():
            self.send_response(204)
            self.end_headers()
            return
        super().do_GET()

    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=str(CHROMIUM), args=FLAGS)
        yield b
        b.close()


def _serve(root: Path):
    handler = functools.partial(_Quiet, directory=str(root))
    server = ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{server.server_address[1]}/"


def _path(url: str, base: str) -> str:
    """The file path under the served directory of a URL under ``base``."""
    return unquote(urlsplit(url).path)[len(urlsplit(base).path):]


def check_pages(browser, root: Path, start: list[str],
                follow: bool) -> tuple[list[str], set[str]]:
    """Open the pages ``start`` (relative to ``root``) and, if ``follow``, every internal
    page they lead to; return one line per problem (empty: all good) and the pages opened."""
    server, base = _serve(root)
    problems: list[str] = []
    page = browser.new_page()
    current = {"url": ""}
    page.on("console", lambda m: m.type == "error" and problems.append(
        f"{current['url']}: console error: {m.text}"))
    page.on("pageerror", lambda e: problems.append(f"{current['url']}: page error: {e}"))
    page.on("requestfailed", lambda r: problems.append(
        f"{current['url']}: request failed: {r.url} ({r.failure})"))
    page.on("response", lambda r: r.status >= 400 and problems.append(
        f"{current['url']}: HTTP {r.status} for {r.url}"))
    todo, seen = list(start), set(start)
    try:
        while todo:
            rel = todo.pop(0)
            current["url"] = rel
            page.goto(base + rel, wait_until="load")
            page.wait_for_load_state("networkidle")
            for src, width in page.evaluate(_IMAGES_JS):
                if not width:
                    problems.append(f"{rel}: image does not load: {src}")
            for src in _parse(root / rel).images:  # src as well as the srcset the browser used
                url = urljoin(base + rel, src)
                if url.startswith(base) and not (root / _path(url, base)).is_file():
                    problems.append(f"{rel}: image file missing: {src}")
            for href in _parse(root / rel).hrefs:
                target = urljoin(base + rel, href)
                if not target.startswith(base):
                    continue  # external: http(s) elsewhere, mailto
                url, frag = urldefrag(target)
                path = _path(url, base)
                file = root / path
                if file.is_dir():
                    file, path = file / "index.html", path.rstrip("/") + "/index.html"
                if not file.is_file():
                    problems.append(f"{rel}: broken link {href!r} (no {path})")
                    continue
                if frag and file.suffix == ".html" and unquote(frag) not in _parse(file).ids:
                    problems.append(f"{rel}: broken link {href!r} (no #{frag} in {path})")
                if follow and file.suffix == ".html" and path not in seen:
                    seen.add(path)
                    todo.append(path)
    finally:
        page.close()
        server.shutdown()
    return problems, seen


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The built site: ``docs/_build/html`` (or ``$CRANKFILM_DOCS_HTML``), built now if absent."""
    if (SITE / "index.html").exists():
        return SITE
    try:
        import sphinx  # noqa: F401
    except ImportError:
        pytest.skip("the site is not built and Sphinx is not installed: "
                    "pip install '.[docs]' && sphinx-build -W -b html docs docs/_build/html")
    out = tmp_path_factory.mktemp("html")
    subprocess.run([sys.executable, "-m", "sphinx", "-W", "-q", "-b", "html",
                    str(ROOT / "docs"), str(out)], check=True, timeout=3000)
    return out


def test_every_page_of_the_site_loads_its_images_and_links_without_console_errors(browser,
                                                                                   site):
    # the index, and the pages no link leads to: the search page (a form) and the indices
    unlinked = [p for p in ("search.html", "genindex.html", "py-modindex.html")
                if (site / p).exists()]
    problems, opened = check_pages(browser, site, ["index.html", *unlinked], follow=True)
    assert not problems, "\n".join(problems)
    # every page of the site was opened
    pages = {p.relative_to(site).as_posix() for p in site.rglob("*.html")
             if not p.relative_to(site).parts[0].startswith("_")}
    assert pages <= opened, sorted(pages - opened)
    # the gallery's figures are part of the site: at least one from each of 5 examples
    figures = [re.fullmatch(r"sphx_glr_(plot_\w+?)_\d{3}\.png", f.name)
               for f in (site / "_images").iterdir()]
    assert len({m.group(1) for m in figures if m}) >= 5


def test_reproduce_report_loads_its_images_and_links_without_console_errors(browser,
                                                                          quick_reproduce):
    problems, _ = check_pages(browser, quick_reproduce, ["report.html"], follow=False)
    assert not problems, "\n".join(problems)
