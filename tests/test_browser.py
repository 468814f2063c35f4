"""The built documentation site and a ``reproduce --quick`` report, opened in a real browser.

Debian's Chromium (``apt-get install -y chromium``, at /usr/bin/chromium), driven by
Playwright. Each page is served over HTTP from 127.0.0.1 and checked for three things:
every image loads (``naturalWidth > 0``), every internal link resolves (the file exists
and so does its ``#fragment``), and nothing goes to the browser console as an error (nor
fails to load). The site check follows every internal link from the index page, so every
page of the site is opened. Every page of the site is also laid out at 1400 and 1920 px
and checked by :func:`layout_problems` (reusable on any page, the report's included):
nothing clipped or wider than the article unless it scrolls in its own box, display
equations that fit, a one-row header, no empty sidebar squeezing the article, and a jump
to a section that leaves its heading below the sticky header.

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
from collections.abc import Sequence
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


# -- layout: nothing clipped, nothing wider than the page, a one-row header, an unsqueezed
# article and section jumps that clear the sticky header.

#: Widths [px] the layout is checked at: a laptop and a full-HD screen.
LAYOUT_WIDTHS = (1400, 1920)

# One line per box that sticks out of the box that shows it: the nearest ancestor inside
# the article that scrolls or clips it sideways, else the article (or the viewport). A
# box shown by a scrolling ancestor is fine; one clipped, or outside the article, is not.
# Display equations (MathJax's mjx-container) are checked on their rendered width.
_LAYOUT_JS = """(o) => {
  const vw = document.documentElement.clientWidth, out = [];
  const article = o.article.map(s => document.querySelector(s)).find(e => e) || document.body;
  const ar = article.getBoundingClientRect();
  const edge = {left: Math.max(0, ar.left), right: Math.min(vw, ar.right)};
  const ox = e => getComputedStyle(e).overflowX;
  const scrolls = e => ['auto', 'scroll'].includes(ox(e));
  const name = e => e.tagName.toLowerCase() + (e.id ? '#' + e.id : '')
    + (typeof e.className === 'string' && e.className
       ? '.' + e.className.trim().split(/\\s+/)[0] : '')
    + ' "' + (e.textContent || '').trim().replace(/\\s+/g, ' ').slice(0, 40) + '"';
  const shownBy = (start) => {
    for (let a = start; a && a !== article; a = a.parentElement)
      if (ox(a) !== 'visible') return a;
    return null;
  };
  const sticksOut = (box, from, what, mustFit) => {
    const r = box.getBoundingClientRect();
    if (!r.width || !r.height) return false;
    const by = shownBy(from);
    if (by && scrolls(by) && !mustFit) return false;
    if (by && getComputedStyle(by).textOverflow === 'ellipsis') return false;  // cut on purpose
    const b = by ? by.getBoundingClientRect() : edge;
    const over = Math.max(r.right - b.right, b.left - r.left);
    if (over <= 1) return false;
    out.push(`${what} ${name(box)} is ${Math.round(r.width)} px wide, ${Math.round(over)} px `
      + (by && scrolls(by) ? `too wide for ${name(by)}, which scrolls`
         : by ? `clipped by ${name(by)}` : 'beyond the article\\'s edge'));
    return true;
  };
  for (const m of article.querySelectorAll('mjx-container[display="true"]')) {
    // the equation within its box, and that box (MathJax's own, if it scrolls) within its
    sticksOut(m.querySelector('mjx-math') || m, m, 'display equation', o.equationsFit)
      || sticksOut(m, m.parentElement, 'display equation box');
  }
  const flagged = new Set();
  for (const e of article.querySelectorAll('*')) {
    if (flagged.has(e.parentElement)) { flagged.add(e); continue; }  // in a reported box
    if (e.closest('mjx-container')) continue;  // checked above, as equations
    const pos = getComputedStyle(e).position;
    if (pos === 'fixed' || pos === 'absolute') continue;
    if (sticksOut(e, e.parentElement, 'element')) flagged.add(e);
  }
  if (document.documentElement.scrollWidth > vw + 1)
    out.push(`the page is ${document.documentElement.scrollWidth} px wide in a ${vw} px window`);
  const header = document.querySelector(o.header);
  const hb = header ? header.getBoundingClientRect() : null;
  if (hb && hb.height > o.maxHeader)
    out.push(`the header is ${Math.round(hb.height)} px high`
      + ` (over ${o.maxHeader} px: more than one row)`);
  const side = document.querySelector(o.sidebar);
  const hasNav = side && Array.from(side.querySelectorAll('nav a[href]'))
    .some(a => a.getBoundingClientRect().width > 0);
  const minArticle = Math.min(o.minArticleShare * vw, o.minArticlePx);
  if (!hasNav && ar.width < minArticle)
    out.push(`the article is ${Math.round(ar.width)} px wide with no section navigation`
      + ` (under ${Math.round(minArticle)} px)`);
  return {problems: out, headerBottom: hb ? hb.bottom : 0};
}"""

# The section heading furthest down that the page can still scroll to the top of the
# window: the one a fragment jump moves most.
_HEADING_JS = """(article) => {
  const root = article.map(s => document.querySelector(s)).find(e => e) || document.body;
  const room = document.documentElement.scrollHeight - window.innerHeight;
  let best = null;
  for (const h of root.querySelectorAll('section[id] > h2, section[id] > h3')) {
    const y = h.getBoundingClientRect().top + window.scrollY;
    if (y > 200 && y <= room) best = h.parentElement.id;
  }
  return best;
}"""


def layout_problems(page, *, article: Sequence[str] = ("article.bd-article", "article", "main"),
                    header: str = "header", sidebar: str = ".bd-sidebar-primary",
                    max_header_px: float = 80.0, min_article_share: float = 0.6,
                    min_article_px: float = 880.0, equations_fit: bool = False) -> list[str]:
    """The layout problems of the page open in ``page`` at its current viewport.

    Parameters
    ----------
    page : playwright.sync_api.Page
        A loaded page; it is left at the fragment it last jumped to.
    article : sequence of str
        CSS selectors of the article, tried in turn (none matching: the body).
    header, sidebar : str
        CSS selectors of the sticky header and the section-navigation sidebar (absent
        ones are not checked).
    max_header_px : float
        Highest header [px] that is still one row.
    min_article_share, min_article_px : float
        Where the sidebar holds no navigation, the article must be at least
        ``min(min_article_share * viewport, min_article_px)`` wide [px].
    equations_fit : bool
        Whether a display equation must fit its box outright; otherwise one wider than
        its box is fine while that box scrolls.

    Returns
    -------
    list of str
        One line per problem, prefixed with the page's path and viewport width; empty:
        nothing clipped, nothing wider than the article, a one-row header, an unsqueezed
        article, and a jump to a section leaves its heading below the header.
    """
    where = f"{urlsplit(page.url).path} at {page.viewport_size['width']} px"
    opts = {"article": list(article), "header": header, "sidebar": sidebar,
            "maxHeader": max_header_px, "minArticleShare": min_article_share,
            "minArticlePx": min_article_px, "equationsFit": equations_fit}
    # MathJax typesets after the load event, and its fonts change the widths
    page.evaluate("async () => { await document.fonts.ready;"
                  " if (window.MathJax?.startup?.promise) await MathJax.startup.promise; }")
    found = page.evaluate(_LAYOUT_JS, opts)
    problems = [f"{where}: {p}" for p in found["problems"]]
    target = page.evaluate(_HEADING_JS, list(article))
    if target:
        page.goto(urldefrag(page.url)[0] + "#" + target, wait_until="load")
        page.wait_for_timeout(300)  # let the scroll (smooth or not) come to rest
        top = page.evaluate("(id) => document.getElementById(id).firstElementChild"
                            ".getBoundingClientRect().top", target)
        bottom = page.evaluate(_LAYOUT_JS, opts)["headerBottom"]
        if top < bottom - 1:
            problems.append(f"{where}: after a jump to #{target} its heading's top is at "
                            f"{top:.0f} px, under the header (bottom {bottom:.0f} px)")
    return problems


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


# A page with a sticky header, an article, a display equation in the structure MathJax
# gives it (mjx-container > mjx-math) and a wide table; STYLE decides how each is boxed.
_LAYOUT_PAGE = """<!DOCTYPE html><html><head><meta charset="utf-8"><style>
body {{ margin: 0; font: 16px sans-serif; }}
header {{ position: sticky; top: 0; height: {header}px; background: #ddd; }}
article {{ width: {article}px; margin: 0 auto; }}
mjx-math {{ display: inline-block; width: 700px; white-space: nowrap; }}
.spacer {{ height: 1500px; }}
{style}
</style></head><body><header>crankfilm</header><article>
<div class="spacer"></div>
<section id="loads"><h2>Loads</h2>
<div class="math"><mjx-container display="true"><mjx-math>F = m a + c v + k x</mjx-math>
</mjx-container></div>
<div class="wrap"><table><tr><td>comparison</td><td>worst error</td><td>holds</td></tr>
</table></div></section><div class="spacer"></div>
</article></body></html>"""

_CLIPPED = """div.math {{ width: 400px; overflow: hidden; }}
table {{ width: {table}px; }}"""
_SCROLLED = """html {{ scroll-padding-top: 70px; }}
div.math {{ width: 400px; overflow-x: auto; }}
.wrap {{ overflow-x: auto; }} table {{ width: {table}px; }}"""


def _layout_of(browser, tmp_path: Path, width: int = 1400, fit: bool = False,
               **page) -> list[str]:
    (tmp_path / "page.html").write_text(_LAYOUT_PAGE.format(**page), encoding="utf-8")
    server, base = _serve(tmp_path)
    view = browser.new_page(viewport={"width": width, "height": 900})
    try:
        view.goto(base + "page.html", wait_until="load")
        return layout_problems(view, equations_fit=fit)
    finally:
        view.close()
        server.shutdown()


def test_layout_problems_reports_a_clipped_equation_and_a_table_wider_than_the_article(
        browser, tmp_path):
    problems = _layout_of(browser, tmp_path, header=60, article=1000,
                          style=_CLIPPED.format(table=1300))
    assert any("display equation" in p and "clipped by div.math" in p for p in problems), \
        problems
    assert any("element table" in p and "beyond the article's edge" in p for p in problems), \
        problems


def test_layout_problems_accepts_a_wide_equation_and_table_that_scroll_in_their_box(
        browser, tmp_path):
    problems = _layout_of(browser, tmp_path, header=60, article=1000,
                          style=_SCROLLED.format(table=1300))
    assert problems == []


def test_layout_problems_reports_a_two_row_header_a_squeezed_article_and_a_hidden_heading(
        browser, tmp_path):
    problems = _layout_of(browser, tmp_path, width=1920, header=110, article=700,
                          style=_SCROLLED.format(table=600))
    assert any("the header is 110 px high" in p for p in problems), problems
    assert any("the article is 700 px wide" in p for p in problems), problems
    assert any("after a jump to #loads" in p for p in problems), problems


def test_layout_problems_demands_equations_that_fit_when_asked(browser, tmp_path):
    problems = _layout_of(browser, tmp_path, fit=True, header=60, article=1000,
                          style=_SCROLLED.format(table=600))
    assert any("display equation" in p and "which scrolls" in p for p in problems), problems


def test_every_page_of_the_site_fits_its_layout_at_desktop_widths(browser, site):
    # nothing clipped or wider than the article, every display equation fits outright,
    # a one-row header, no empty sidebar squeezing the article, jumps clear the header
    pages = sorted(p.relative_to(site).as_posix() for p in site.rglob("*.html")
                   if not p.relative_to(site).parts[0].startswith("_"))
    server, base = _serve(site)
    problems: list[str] = []
    try:
        for width in LAYOUT_WIDTHS:
            view = browser.new_page(viewport={"width": width, "height": 900})
            for rel in pages:
                view.goto(base + rel, wait_until="load")
                view.wait_for_load_state("networkidle")
                problems += layout_problems(view, equations_fit=True)
            view.close()
    finally:
        server.shutdown()
    assert not problems, "\n".join(problems)


def test_reproduce_report_fits_its_layout_at_desktop_widths(browser, quick_reproduce):
    # Table 2, the stability and power-split tables scroll inside their own boxes; nothing
    # (figure, table, caption) is wider than the page's body or clipped
    server, base = _serve(quick_reproduce)
    problems: list[str] = []
    try:
        for width in LAYOUT_WIDTHS:
            view = browser.new_page(viewport={"width": width, "height": 900})
            view.goto(base + "report.html", wait_until="load")
            problems += layout_problems(view, article=("body",))
            view.close()
    finally:
        server.shutdown()
    assert not problems, "\n".join(problems)
