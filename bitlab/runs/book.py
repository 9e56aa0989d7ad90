"""The compendium as a static web site ("the book"), built offline with nbconvert.

``make html`` (``python -m bitlab.runs.book build``) converts every notebook, in reading order, to an HTML
page with a navigation bar (contents, previous, next), turns "notebook 06" in the text into a link,
shows each figure as its SVG with the alt text of its caption, and adds an index (table of contents
with runtimes), a figure list, a references page and a nomenclature page (``book/*.md``).
:func:`check_site` then verifies that every internal link and image of the site resolves.

The site is self-contained: MathJax 2 is copied into ``_static/mathjax`` from the ``jupyter-server-mathjax``
package (only what TeX input with the HTML-CSS output and its STIX-Web fonts needs, see
:func:`copy_mathjax`), and the lab template's CDN scripts (require.js, mermaid, the widget renderer) are left
out, since no stored output uses them: the pages load nothing from the network. The link rewriting
(:func:`bitlab.runs.links.link_notebook_mentions`) lives in :mod:`bitlab.runs.links`.

The figure list is also written to ``figures/README.md`` (``python -m bitlab.runs.book figures``), from
the caption cells under each figure: a markdown cell whose paragraphs start with ``**Figure N.M**``
and contain ``cf. thesis ...``, the file link ``../figures/<name>.svg`` and ``*Alt text:* ...``.
"""
from __future__ import annotations

import argparse
import copy
import html
import json
import re
import shutil
import sys
from html.parser import HTMLParser
from pathlib import Path

from .. import paths
from ..plotting import stored_alt_text
from .links import link_notebook_mentions, notebook_files, number_to_file, site_links

__all__ = ["BOOK_SOURCES", "REMOVE_INPUT_TAGS", "front_door_lede", "MATHJAX_DIR", "MATHJAX_URL", "reading_order", "notebook_title", "figure_index",
           "figures_readme", "write_figures_readme", "mathjax_source", "copy_mathjax",
           "exporter", "build", "check_site", "main"]   # link_... from .links

#: Cell tags whose cells the book shows without their code (nbconvert's TagRemovePreprocessor).
REMOVE_INPUT_TAGS = ("remove-input",)

#: Markdown sources of the book's own pages (references, nomenclature).
BOOK_SOURCES: Path = paths.ROOT / "book"

_FIG_PARA = re.compile(r"\*\*Figure (?P<number>[0-9]+\.[0-9]+)\*\*(?P<body>.*?)(?=\n\s*\n\s*\*\*Figure |\Z)", re.S)
_FIG_FILE = re.compile(r"\.\./figures/(?P<name>[A-Za-z0-9_\-]+)\.svg")
_FIG_THESIS = re.compile(r"cf\. (?P<ref>thesis [^.;)]*(?:\.[^.;)]*)?)", re.I)
_FIG_ALT = re.compile(r"\*Alt text:\*\s*(?P<alt>.+?)\s*(?:\n\s*\n|\Z)", re.S)


# ----------------------------------------------------------------------------------------- notebooks
def _read(path: Path) -> dict:
    """A notebook as a dict with every ``source`` a single string."""
    nb = json.loads(Path(path).read_text())
    for cell in nb["cells"]:
        if isinstance(cell.get("source"), list):
            cell["source"] = "".join(cell["source"])
        for out in cell.get("outputs", []):
            if isinstance(out.get("text"), list):
                out["text"] = "".join(out["text"])
            for k, v in out.get("data", {}).items():
                if isinstance(v, list):
                    out["data"][k] = "".join(v)
    return nb


def notebook_title(nb: dict) -> str:
    """The first level-1 heading of a notebook (without the ``#``).

    Parameters
    ----------
    nb : dict
        A notebook as read by :func:`nbformat.read` (or its JSON).
    """
    for cell in nb["cells"]:
        if cell["cell_type"] == "markdown":
            for line in "".join(cell["source"]).splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return "untitled"


def _header_field(nb: dict, field: str) -> str | None:
    """``field`` of a chapter header (a line ``**Field:** value`` in the first markdown cell)."""
    for cell in nb["cells"][:2]:
        if cell["cell_type"] == "markdown":
            m = re.search(rf"\*\*{re.escape(field)}:?\*\*:?\s*(.+?)(?:\s+·\s+\*\*|\n|$)", "".join(cell["source"]))
            if m:
                return m.group(1).strip()
    return None


def reading_order() -> list:
    """One dict per notebook in reading order: ``file``, ``stem``, ``number``, ``title``, ``sections``
    (thesis sections from its header), ``runtime_s`` (last measured by ``bitlab reproduce``)."""
    from .execution import read_runtimes

    runtimes = read_runtimes()
    out = []
    for p in notebook_files():
        nb = _read(p)
        out.append({"file": p.name, "stem": p.stem, "number": p.name.split("-", 1)[0], "title": notebook_title(nb),
                    "sections": _header_field(nb, "Thesis sections"), "runtime_s": runtimes.get(p.stem)})
    return out


# ------------------------------------------------------------------------------------------- figures
def _thesis_reference(body: str) -> str | None:
    """The parenthesis right after ``**Figure N.M**`` without its ``cf.``: "thesis Figs. 5-4 to 5-9"."""
    text = body.lstrip()
    if not text.startswith("("):
        m = _FIG_THESIS.search(body)
        return m.group("ref").strip() if m else None
    depth = 0
    for k, ch in enumerate(text):
        depth += (ch == "(") - (ch == ")")
        if depth == 0:
            inner = text[1:k].strip()
            return inner[4:].strip() if inner.lower().startswith("cf. ") else inner
    return None


def _captions(nb: dict):
    """(figure cell index, caption cell index, number, file stem, thesis figure, alt text) per figure."""
    cells = nb["cells"]
    for i, cell in enumerate(cells):
        if cell["cell_type"] != "markdown":
            continue
        src = "".join(cell["source"])
        for m in _FIG_PARA.finditer(src):
            body = m.group("body")
            f = _FIG_FILE.search(body)
            t = _thesis_reference(body)
            a = _FIG_ALT.search(body)
            fig_cell = i - 1
            while fig_cell >= 0 and cells[fig_cell]["cell_type"] != "code":
                fig_cell -= 1
            stored = stored_alt_text(f.group("name")) if f else None       # generated from the figure's data
            yield {"figure": m.group("number"), "file": f.group("name") if f else None, "thesis": t or "—",
                   "alt": stored or (a.group("alt").strip() if a else None),
                   "caption_cell": i, "figure_cell": fig_cell}


def figure_index() -> list:
    """Every captioned figure of every notebook: figure number, file, notebook, cell, thesis figure, alt."""
    out = []
    for p in notebook_files():
        for c in _captions(_read(p)):
            out.append(c | {"notebook": p.name})
    return out


def figures_readme() -> str:
    """The text of ``figures/README.md``."""
    lines = ["# Figures", "",
             "Written by the notebooks through `bitlab.plotting.save_figure`: each as SVG and as a 300-dpi PNG,",
             "deterministically (no dates or versions inside). Generated from the caption cells by",
             "`python -m bitlab.runs.book figures`; do not edit by hand. *cell* is the 0-based index of the code cell",
             "that draws the figure. The alt text is the one stored in the figure's files, generated from the data",
             "the figure draws (`bitlab.plotting.figure_alt_text`), else the caption's.", "",
             "| figure | file | notebook | cell | thesis figure | alt text |", "|---|---|---|---|---|---|"]
    for f in figure_index():
        name = f["file"] or "?"
        lines.append(f"| {f['figure']} | [{name}.svg]({name}.svg), [png]({name}.png) | "
                     f"[{f['notebook']}](../notebooks/{f['notebook']}) | {f['figure_cell']} | {f['thesis']} | "
                     f"{(f['alt'] or '').replace('|', '/')} |")
    return "\n".join(lines) + "\n"


def write_figures_readme() -> Path:
    """Write ``figures/README.md`` (only if its text changed)."""
    path = paths.FIGURES / "README.md"
    text = figures_readme()
    if not path.exists() or path.read_text() != text:
        from ..provenance import write_text_atomic
        write_text_atomic(path, text)
    return path


# ------------------------------------------------------------------------------------------ mathjax
#: Where the site keeps its copy of MathJax (relative to the site's root, where every page lives).
MATHJAX_DIR = "_static/mathjax"
#: The script every page loads: MathJax 2's combined TeX/MathML configuration with the Safe extension
#: (what nbconvert's CDN default ``TeX-AMS_CHTML-full,Safe`` does, with the HTML-CSS output: the package
#: ships no CommonHTML output).
MATHJAX_URL = f"{MATHJAX_DIR}/MathJax.js?config=TeX-AMS-MML_HTMLorMML-full,Safe"
# what of the package's MathJax the pages need: the combined configuration preloads TeX and MathML input,
# the HTML-CSS output, tex2jax, the menu and zoom; the rest is loaded on demand (TeX extensions such as
# cancel or bbox, HTML-CSS autoloads, the STIX-Web fonts and their metrics, operator tables, English menu
# texts). Left out: the SVG output, the accessibility explorer (a11y, 3.7 MB) and 40 translations.
_MATHJAX_FILES = ("LICENSE", "MathJax.js", "config", "extensions", "jax/input", "jax/element", "jax/output/HTML-CSS",
                  "fonts/HTML-CSS/STIX-Web/woff", "localization/en")
_MATHJAX_SKIP = ("extensions/a11y",)
# the fonts the HTML-CSS output uses: the package ships STIX-Web only (MathJax's default web font is TeX)
_MATHJAX_CONFIG = """<script type="text/x-mathjax-config">
MathJax.Hub.Config({"HTML-CSS": {availableFonts: [], preferredFont: null, webFont: "STIX-Web", imageFont: null}});
</script>"""
# the lab template without its network references: MathJax from the site, no require.js (nothing uses it),
# no mermaid and no widget renderer (both from a CDN; no stored output has a diagram or a widget state)
_TEMPLATE_NAME = "bitlab_book.html.j2"
_TEMPLATE = """{%- extends 'index.html.j2' -%}
{%- block html_head_js_requirejs -%}{%- endblock html_head_js_requirejs -%}
{%- block jupyter_widgets -%}{%- endblock jupyter_widgets -%}
{%- block html_head_js_mermaidjs -%}{%- endblock html_head_js_mermaidjs -%}
{%- block html_head_js_mathjax -%}
""" + _MATHJAX_CONFIG + """
{{ super() }}
{%- endblock html_head_js_mathjax -%}
"""


def mathjax_source() -> Path:
    """The MathJax 2 distribution of the installed ``jupyter-server-mathjax`` package (its ``static`` folder)."""
    try:
        import jupyter_server_mathjax
    except ImportError as exc:   # pragma: no cover - pinned in requirements.lock
        raise ImportError("the book needs jupyter-server-mathjax (pinned in requirements.lock; `make install`)") from exc
    src = Path(jupyter_server_mathjax.__file__).parent / "static"
    if not (src / "MathJax.js").exists():   # pragma: no cover
        raise FileNotFoundError(f"no MathJax.js in {src}")
    return src


def copy_mathjax(out_dir) -> int:
    """Copy the MathJax files the pages need into ``out_dir / MATHJAX_DIR``; return their size in bytes.

    Files already there with the same size and modification time are not copied again.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        The site's folder.
    """
    src, dst = mathjax_source(), Path(out_dir) / MATHJAX_DIR
    total = 0
    for rel in _MATHJAX_FILES:
        top = src / rel
        for f in sorted([top] if top.is_file() else top.rglob("*")):
            r = f.relative_to(src).as_posix()
            if not f.is_file() or any(r.startswith(s + "/") for s in _MATHJAX_SKIP):
                continue
            target = dst / r
            st = f.stat()
            if not (target.exists() and target.stat().st_size == st.st_size
                    and int(target.stat().st_mtime) == int(st.st_mtime)):
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(f, target)
            total += st.st_size
    return total


def exporter():
    """nbconvert's HTMLExporter with the lab template, no prompts, MathJax from the site, no CDN scripts."""
    from jinja2 import DictLoader
    from nbconvert import HTMLExporter

    from traitlets.config import Config

    config = Config()          # a cell tagged "remove-input" shows only its output in the book (the summary's code)
    config.TagRemovePreprocessor.enabled = True
    config.TagRemovePreprocessor.remove_input_tags = set(REMOVE_INPUT_TAGS)
    exp = HTMLExporter(template_name="lab", template_file=_TEMPLATE_NAME, config=config,
                       extra_loaders=[DictLoader({_TEMPLATE_NAME: _TEMPLATE})], mathjax_url=MATHJAX_URL)
    exp.exclude_input_prompt = True
    exp.exclude_output_prompt = True
    return exp


# -------------------------------------------------------------------------------------------- build
_CSS = """
nav.bitlab-nav { position: sticky; top: 0; z-index: 10; background: #f7f7f7; border-bottom: 1px solid #ddd;
  padding: 6px 16px; font: 14px/1.4 system-ui, sans-serif; }
nav.bitlab-nav a { margin-right: 1.2em; }
figure.bitlab-figure img { max-width: 100%; height: auto; background: white; }
body.bitlab-page { max-width: 60em; margin: 1em auto; padding: 0 1em; font: 15px/1.5 system-ui, sans-serif; }
table.bitlab-toc td, table.bitlab-toc th { text-align: left; padding: 2px 10px; vertical-align: top; }
"""


def _nav(prev_: tuple | None, next_: tuple | None) -> str:
    bits = ['<a href="index.html">Contents</a>', '<a href="figures.html">Figures</a>',
            '<a href="references.html">References</a>', '<a href="nomenclature.html">Nomenclature</a>']
    if prev_:
        bits.append(f'<a href="{prev_[0]}">&larr; {html.escape(prev_[1])}</a>')
    if next_:
        bits.append(f'<a href="{next_[0]}">{html.escape(next_[1])} &rarr;</a>')
    return f'<nav class="bitlab-nav">{" ".join(bits)}</nav>'


def _insert_nav(page: str, nav: str) -> str:
    page = page.replace("</head>", f"<style>{_CSS}</style>\n</head>", 1)
    return re.sub(r"(<body[^>]*>)", lambda m: m.group(1) + "\n" + nav, page, count=1)


def _book_notebook(nb: dict, numbers: dict) -> dict:
    """A copy of ``nb`` prepared for the site: links to .html, figures as SVG files with alt text."""
    nb = copy.deepcopy(nb)
    caps = {}
    for c in _captions(nb):
        caps.setdefault(c["figure_cell"], []).append(c)
    for i, cell in enumerate(nb["cells"]):
        if cell["cell_type"] == "markdown":
            cell["source"] = site_links(link_notebook_mentions("".join(cell["source"]), ".html", numbers))
        for out in cell.get("outputs", []):
            for mime in ("text/html", "text/markdown"):
                if mime in out.get("data", {}):
                    out["data"][mime] = site_links("".join(out["data"][mime]))
        if cell["cell_type"] == "code" and i in caps:
            outs = [o for o in cell.get("outputs", []) if "image/png" not in o.get("data", {})]
            for c in caps[i]:
                if not c["file"]:
                    continue
                alt = html.escape(c["alt"] or f"Figure {c['figure']}", quote=True)
                outs.append({"output_type": "display_data", "metadata": {},
                             "data": {"text/html": f'<figure class="bitlab-figure"><img src="figures/{c["file"]}.svg" '
                                                   f'alt="{alt}"></figure>',
                                      "text/plain": f"Figure {c['figure']}"}})
            cell["outputs"] = outs
    return nb


def _markdown_page(markdown: str, title: str, nav: str, exp) -> str:
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell(markdown)]
    nb.metadata["title"] = title
    body, _ = exp.from_notebook_node(nb)
    return _insert_nav(body, nav)


def front_door_lede() -> str:
    """The summary notebook's answer as its last run stored it (its first Markdown output, "**In short.** ..."),
    with links for the site; empty if the summary has not been executed."""
    nb = _read(paths.NOTEBOOKS / "00-summary.ipynb")
    for cell in nb["cells"]:
        for out in cell.get("outputs", []):
            text = out.get("data", {}).get("text/markdown", "")
            if text.startswith("**In short.**"):
                return site_links(link_notebook_mentions(text, ".html", number_to_file()))
    return ""


def _index_markdown(order: list) -> str:
    lines = ["# bitlab: the compendium", "",
             "*Innovations in Rotary Drill Bit Design to Reduce Vibration and Improve Durability*, reproduced, "
             "checked and extended.", "", front_door_lede(), "",
             "Start with the [summary](00-summary.html); the chapters follow the thesis. Runtimes are those "
             "recorded by `bitlab reproduce --record-runtimes` (one BLAS thread).", "",
             "| # | notebook | thesis sections | runtime |", "|---|---|---|---|"]
    for o in order:
        rt = f"{o['runtime_s']:.0f} s" if o["runtime_s"] else "—"
        lines.append(f"| {o['number']} | [{o['title']}]({o['stem']}.html) | {o['sections'] or '—'} | {rt} |")
    lines += ["", "Also: [all figures](figures.html) · [references](references.html) · "
              "[nomenclature](nomenclature.html) · [README](readme.html)", ""]
    return "\n".join(lines)


def _figures_markdown(figs: list) -> str:
    lines = ["# Figures", "", "Every figure of the compendium, with the thesis figure it reproduces or extends.", ""]
    for f in figs:
        stem = Path(f["notebook"]).stem
        lines += [f"## Figure {f['figure']} ({f['thesis']})", "",
                  f'<img src="figures/{f["file"]}.svg" alt="{html.escape(f["alt"] or "", quote=True)}" '
                  f'style="max-width:100%">', "",
                  f"From [{f['notebook']}]({stem}.html), cell {f['figure_cell']}. "
                  f"Files: [SVG](figures/{f['file']}.svg), [PNG, 300 dpi](figures/{f['file']}.png).", ""]
    return "\n".join(lines)


def build(out_dir=None, notebooks=None) -> Path:
    """Build the site into ``out_dir`` (default ``build/html``) and return its path.

    ``notebooks``: optional subset of notebook file names (all by default). Nothing is executed: the
    pages show the stored outputs, which nbval keeps equal to a fresh run.

    Parameters
    ----------
    out_dir : str or path, optional
        Output folder (created); default ``build/html``.
    notebooks : list of str, optional
        Notebook file names to build; default all.
    """
    import nbformat

    out = Path(out_dir or paths.ROOT / "build" / "html")
    out.mkdir(parents=True, exist_ok=True)
    exp = exporter()
    copy_mathjax(out)
    numbers = number_to_file()
    order = [o for o in reading_order() if not notebooks or o["file"] in notebooks]
    (out / "figures").mkdir(exist_ok=True)
    for f in sorted(paths.FIGURES.glob("*")):
        if f.suffix in (".svg", ".png", ".pdf"):
            shutil.copy2(f, out / "figures" / f.name)
    for k, o in enumerate(order):
        nb = nbformat.from_dict(_book_notebook(_read(paths.NOTEBOOKS / o["file"]), numbers))
        nb.metadata["title"] = o["title"]
        body, _ = exp.from_notebook_node(nb)
        prev_ = (f"{order[k - 1]['stem']}.html", order[k - 1]["number"]) if k else None
        next_ = (f"{order[k + 1]['stem']}.html", order[k + 1]["number"]) if k + 1 < len(order) else None
        (out / f"{o['stem']}.html").write_text(_insert_nav(body, _nav(prev_, next_)))
    nav = _nav(None, (f"{order[0]['stem']}.html", order[0]["number"]) if order else None)
    pages = {"index.html": ("Contents", _index_markdown(order)),
             "figures.html": ("Figures", _figures_markdown([f for f in figure_index() if f["file"]
                                                            and any(o["file"] == f["notebook"] for o in order)]))}
    for name in ("references", "nomenclature"):
        src = BOOK_SOURCES / f"{name}.md"
        pages[f"{name}.html"] = (name.capitalize(), link_notebook_mentions(src.read_text(), ".html", numbers))
    readme = (paths.ROOT / "README.md").read_text()
    readme = re.sub(r"`notebooks/(\d\d[a-z]?-[A-Za-z0-9_\-]+)\.ipynb`", r"[`\1`](\1.html)", readme)
    pages["readme.html"] = ("README", readme)
    for name, (title, md) in pages.items():
        (out / name).write_text(_markdown_page(md, title, nav, exp))
    return out


# ------------------------------------------------------------------------------------------- checks
class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links, self.ids = [], set()

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        for key in ("href", "src"):
            if a.get(key) and tag in ("a", "img", "link", "script", "source"):
                self.links.append((tag, a[key]))


def check_site(out_dir) -> list:
    """Problems of a built site: internal links or images that do not resolve, figures not shown, anything
    a page would load from the network (a script, stylesheet or image with an ``http(s)`` address).

    Returns a list of strings (empty when the site is sound). External links (``<a href="http...">``,
    ``mailto``) and ``data:`` URIs are not followed.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        The built site's folder.
    """
    out = Path(out_dir)
    problems = []
    shown = set()
    for page in sorted(out.glob("*.html")):
        parser = _Links()
        parser.feed(page.read_text())
        for tag, link in parser.links:
            if tag != "a" and re.match(r"^(https?:)?//", link):
                problems.append(f"{page.name}: {tag} -> {link} is loaded from the network")
                continue
            if re.match(r"^(https?:|mailto:|data:|javascript:)", link) or link.startswith("#"):
                continue
            target = link.split("#", 1)[0].split("?", 1)[0]
            if not target:
                continue
            if not (page.parent / target).resolve().exists():
                problems.append(f"{page.name}: {tag} -> {link} does not resolve")
            if target.startswith("figures/"):
                shown.add(Path(target).stem)
    for fig in sorted(paths.FIGURES.glob("*.svg")):
        if fig.stem not in shown:
            problems.append(f"figure {fig.name} is not shown on any page")
        if not (out / "figures" / fig.name).exists():
            problems.append(f"figure {fig.name} is missing from the site")
    return problems


def main(argv=None) -> int:
    """``python -m bitlab.runs.book build [--out DIR]`` (exit 1 on a broken link) or ``... figures``.

    Parameters
    ----------
    argv : list of str, optional
        The command-line arguments (default ``sys.argv[1:]``).
    """
    parser = argparse.ArgumentParser(prog="python -m bitlab.runs.book", description="build the compendium's web site")
    sub = parser.add_subparsers(dest="command", required=True)
    b = sub.add_parser("build", help="build the site (default build/html) and check its links")
    b.add_argument("--out", default=None)
    sub.add_parser("figures", help="write figures/README.md from the caption cells")
    args = parser.parse_args(argv)
    if args.command == "figures":
        print(write_figures_readme().relative_to(paths.ROOT))
        return 0
    import time
    t0 = time.perf_counter()
    out = build(args.out)
    problems = check_site(out)
    for p in problems:
        print("book:", p, file=sys.stderr)
    print(f"book: {len(list(out.glob('*.html')))} pages in {out} ({time.perf_counter() - t0:.1f} s), "
          f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
