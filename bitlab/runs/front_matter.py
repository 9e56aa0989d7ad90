"""The summary notebook's lists of notebooks and figures (notebook 00), built from :mod:`bitlab.runs.book`."""
from __future__ import annotations

import pandas as pd

from . import book

__all__ = ["KEY_FIGURES", "figure_list_markdown", "key_figures_markdown", "reading_order_table"]

#: The figures the summary shows inline: the two models' verdicts on the 24 cases, the physical model's
#: verdicts across its assumptions, and the bearings' life against their static safety.
KEY_FIGURES = ("06_converged_model", "11_physical_verdict_map", "08_life_vs_safety_tradeoff")


def reading_order_table() -> pd.DataFrame:
    """The notebooks in reading order, indexed by number: a link to each (HTML ``<a>`` with its title), the
    thesis sections it covers and its last measured runtime (s, ``bitlab reproduce --record-runtimes``)."""
    order = pd.DataFrame(book.reading_order()).set_index("number")
    order["notebook"] = [f'<a href="{f}">{t}</a>' for f, t in zip(order["file"], order["title"])]
    return order[["notebook", "sections", "runtime_s"]].rename(columns={"sections": "thesis sections",
                                                                         "runtime_s": "runtime (s)"})


def figure_list_markdown() -> str:
    """One Markdown bullet per captioned figure (:func:`bitlab.runs.book.figure_index`): its number, the thesis
    figure it reproduces or extends, links to the SVG and PNG in ``figures/``, and the notebook and cell."""
    return "\n".join(f"* **Figure {f['figure']}** ({f['thesis']}): [SVG](../figures/{f['file']}.svg) · "
                     f"[PNG](../figures/{f['file']}.png), in [notebook {f['notebook'][:f['notebook'].index('-')]}]"
                     f"({f['notebook']})" for f in book.figure_index())


def key_figures_markdown(names=KEY_FIGURES) -> str:
    """The key figures as Markdown images (SVG from ``figures/``, with their captions' alt text), each with its
    number, the thesis figure it extends and a link to the notebook that draws and explains it.

    Parameters
    ----------
    names : sequence of str
        File stems in ``figures/`` (default :data:`KEY_FIGURES`); each must be a captioned figure.
    """
    index = {f["file"]: f for f in book.figure_index()}
    missing = [n for n in names if n not in index]
    if missing:
        raise ValueError(f"names = {missing!r}: not captioned figures; allowed: {sorted(index)}")
    parts = []
    for n in names:
        f = index[n]
        number = f["notebook"][:f["notebook"].index("-")]
        alt = " ".join((f["alt"] or f"Figure {f['figure']}").split()).replace("[", "(").replace("]", ")")
        parts.append(f"![{alt}](../figures/{n}.svg)\n\n**Figure {f['figure']}** ({f['thesis']}), "
                     f"drawn and explained in [notebook {number}]({f['notebook']}).")
    return "\n\n".join(parts)
