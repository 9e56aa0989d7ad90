"""The book works offline (issue "Green and clean on any machine"): no page of ``make html`` loads anything
from the network, and the MathJax it loads instead is in the site.

Two notebooks with mathematics (07 and 08, inline TeX) are built into a temporary folder with
:func:`bitlab.runs.book.build`; every page is parsed and any ``http(s)://`` (or protocol-relative ``//``)
address in a ``<script src>``, ``<link href>``, ``<img src>``, ``<source>``/``<iframe>``/``<embed>`` address,
an inline ``<script>``, or a CSS ``@import`` / ``url()`` (in ``<style>`` or a ``style`` attribute; CSS
comments are not addresses) fails the test. The MathJax script the pages load, its configuration files,
output jax and web fonts must exist in the site. The browser check (MathJax really typesets with the
network blocked) is tests/browser/test_book_offline.py.
"""
from __future__ import annotations

import re
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import parse_qs, urlsplit

import pytest

from bitlab.runs import book

MATH_NOTEBOOKS = ["07-bearing-design-criteria.ipynb", "08-bit-dynamics-and-bearing-design.ipynb"]
REMOTE = re.compile(r"^\s*(?:https?:)?//", re.I)
CSS_COMMENT = re.compile(r"/\*.*?\*/", re.S)
CSS_URL = re.compile(r"""url\(\s*(['"]?)(?P<url>[^'")]*)\1\s*\)|@import\s+(['"])(?P<imp>[^'"]*)\3""", re.I)


class _Page(HTMLParser):
    """Every address a page loads: (where, address); plus its inline scripts and CSS."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.loads, self.css, self.scripts, self.mathjax = [], [], [], []
        self._in = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for key in {"script": ("src",), "link": ("href",), "img": ("src", "srcset"), "source": ("src", "srcset"),
                    "iframe": ("src",), "embed": ("src",), "video": ("src", "poster"), "audio": ("src",),
                    "object": ("data",), "input": ("src",)}.get(tag, ()):
            if a.get(key):
                self.loads.append((f"<{tag} {key}>", a[key]))
        if tag == "script" and a.get("src") and "MathJax.js" in a["src"]:
            self.mathjax.append(a["src"])
        if a.get("style"):
            self.css.append(a["style"])
        if tag in ("style", "script"):
            self._in = tag

    def handle_endtag(self, tag):
        if tag == self._in:
            self._in = None

    def handle_data(self, data):
        if self._in == "style":
            self.css.append(data)
        elif self._in == "script":
            self.scripts.append(data)


def network_references(text: str) -> list:
    """(where, address) of everything ``text`` (an HTML page) would fetch from the network."""
    page = _Page()
    page.feed(text)
    bad = [(where, url) for where, url in page.loads
           if any(REMOTE.match(u.strip().split(" ")[0]) for u in url.split(","))]
    for css in page.css:
        for m in CSS_URL.finditer(CSS_COMMENT.sub("", css)):
            url = m.group("url") if m.group("url") is not None else m.group("imp")
            if REMOTE.match(url):
                bad.append(("CSS url()/@import", url))
    for js in page.scripts:
        bad += [("inline <script>", m.group(0)) for m in re.finditer(r"https?://[^\s'\"`)]+", js)]
    return bad


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    return book.build(tmp_path_factory.mktemp("book") / "site", MATH_NOTEBOOKS)


def test_the_scanner_sees_network_references():
    page = ('<html><head><script src="https://cdn.example/x.js"></script><link rel="stylesheet" '
            'href="//cdn.example/x.css"><style>/* https://in.a.comment */ @import "http://x/y.css"; '
            'a { background: url(https://x/y.png) } b { background: url(data:image/png;base64,AAAA) }</style>'
            '<script>import("https://x/m.mjs")</script></head><body><img src="http://x/i.png">'
            '<div style="background: url(\'https://x/z.png\')"></div><a href="https://fine.example">ok</a>'
            '<img src="figures/local.svg"></body></html>')
    found = {url for _, url in network_references(page)}
    assert found == {"https://cdn.example/x.js", "//cdn.example/x.css", "http://x/y.css", "https://x/y.png",
                     "https://x/m.mjs", "http://x/i.png", "https://x/z.png"}


def test_the_built_pages_load_nothing_from_the_network(site):
    pages = sorted(site.glob("*.html"))
    assert {f"{Path(n).stem}.html" for n in MATH_NOTEBOOKS} <= {p.name for p in pages}
    problems = {p.name: network_references(p.read_text()) for p in pages}
    assert {k: v for k, v in problems.items() if v} == {}
    # check_site (run by `make html`) reports the same: a subset's links to other chapters are its only complaint
    problems = book.check_site(site)
    assert [p for p in problems if "network" in p] == []
    assert all(p.endswith("does not resolve") and ".html" in p or p.startswith("figure ") for p in problems)


def test_mathjax_is_served_from_the_site(site):
    for name in MATH_NOTEBOOKS:
        page = site / f"{Path(name).stem}.html"
        text = page.read_text()
        assert re.search(r"(?<![$\\])\$[^$\n]+\$", text), f"{name} has no inline TeX left for MathJax"
        parser = _Page()
        parser.feed(text)
        assert len(parser.mathjax) == 1, parser.mathjax
        url = urlsplit(parser.mathjax[0])
        script = (page.parent / url.path).resolve()
        assert script.is_file() and script.is_relative_to(site.resolve()), script
        root = script.parent
        configs = parse_qs(url.query)["config"][0].split(",")
        assert configs == ["TeX-AMS-MML_HTMLorMML-full", "Safe"]
        for c in configs:
            assert (root / "config" / f"{c}.js").is_file(), c
        # what the configuration loads on demand: the HTML-CSS output and its STIX-Web fonts (set in the page)
        assert 'webFont: "STIX-Web"' in text
        for rel in ("jax/output/HTML-CSS/autoload/menclose.js", "jax/output/HTML-CSS/fonts/STIX-Web/fontdata.js",
                    "fonts/HTML-CSS/STIX-Web/woff/STIXMathJax_Main-Regular.woff", "jax/input/TeX/config.js",
                    "jax/element/mml/optable/BasicLatin.js", "extensions/tex2jax.js", "extensions/Safe.js",
                    "extensions/TeX/cancel.js", "localization/en/en.js", "LICENSE"):
            assert (root / rel).is_file(), rel


def test_the_copied_mathjax_is_small(site):
    files = [f for f in (site / book.MATHJAX_DIR).rglob("*") if f.is_file()]
    size = sum(f.stat().st_size for f in files)
    assert 1_000_000 < size < 4_000_000, size            # 2.2 MB: no SVG output, no a11y, no translations
    assert not (site / book.MATHJAX_DIR / "jax" / "output" / "SVG").exists()
    assert book.copy_mathjax(site) == size                # a second build copies nothing new
