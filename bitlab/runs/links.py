"""Links of the compendium's web site (:mod:`bitlab.runs.book`): "notebook 06" in markdown turned into a link,
and links written for the repository rewritten for the site.
"""
from __future__ import annotations

import re
from pathlib import Path

from .. import paths

__all__ = ["SITE_PAGES", "link_notebook_mentions", "notebook_files", "number_to_file", "site_links"]


def notebook_files() -> list:
    """The numbered notebooks ``notebooks/NN-*.ipynb`` (and ``NNa-*``) as paths, sorted by name (the reading order)."""
    books = sorted(p for p in paths.NOTEBOOKS.glob("[0-9][0-9]*-*.ipynb") if p.name[:2].isdigit())
    return books


def number_to_file() -> dict:
    """Notebook number (``"06"``, ``"05a"``) -> file name of every numbered notebook."""
    return {p.name.split("-", 1)[0]: p.name for p in notebook_files()}


_MENTION = re.compile(r"(?<![\[\w/`-])(?P<word>[Nn]otebooks?) (?P<num>\d\d[a-z]?)(?![\w\]-])")


def link_notebook_mentions(markdown: str, target_suffix: str = ".ipynb", numbers: dict | None = None) -> str:
    """Turn "notebook 06" in ``markdown`` into ``[notebook 06](06-....ipynb)`` (code spans and existing
    links untouched).

    Parameters
    ----------
    markdown : str
        Markdown text.
    target_suffix : str, default ".ipynb"
        Suffix of the link target (".html" for the built site).
    numbers : dict, optional
        Notebook number -> file name; default the notebooks in ``notebooks/``.
    """
    numbers = numbers or number_to_file()
    parts = re.split(r"(```.*?```|`[^`\n]*`|\[[^\]]*\]\([^)]*\))", markdown, flags=re.S)
    for i in range(0, len(parts), 2):
        def repl(m):
            f = numbers.get(m.group("num"))
            if not f:
                return m.group(0)
            return f"[{m.group('word')} {m.group('num')}]({Path(f).stem}{target_suffix})"
        parts[i] = _MENTION.sub(repl, parts[i])
    return "".join(parts)


#: Repository links to the book's own pages -> their site pages.
SITE_PAGES = {"../README.md": "readme.html", "../book/references.md": "references.html",
              "../book/nomenclature.md": "nomenclature.html"}


def site_links(text: str) -> str:
    """Links written for the repository (notebooks, ``../figures/``, README, book pages) rewritten for the site.

    Parameters
    ----------
    text : str
        Markdown or HTML of a notebook cell, as written for the repository.
    """
    text = re.sub(r"(\(|href=\")((?:\.\./notebooks/|\./)?)(\d\d[a-z]?-[A-Za-z0-9_\-]+)\.ipynb(#[^)\"]*)?",
                  lambda m: f"{m.group(1)}{m.group(3)}.html{m.group(4) or ''}", text)
    text = text.replace("](../figures/", "](figures/").replace('"../figures/', '"figures/')
    for old, new in SITE_PAGES.items():
        text = text.replace(f"]({old})", f"]({new})").replace(f'href="{old}"', f'href="{new}"')
    return text
