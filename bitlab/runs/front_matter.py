"""The summary notebook's lists of notebooks and figures (notebook 00), built from :mod:`bitlab.runs.book`."""
from __future__ import annotations

import pandas as pd

from . import book

__all__ = ["reading_order_table", "figure_list_markdown"]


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
    return "\n".join(f"* **Figure {f['figure']}** ({f['thesis']}): [{f['file']}.svg](../figures/{f['file']}.svg) · "
                     f"[PNG](../figures/{f['file']}.png), in [{f['notebook']}]({f['notebook']}), cell {f['figure_cell']}"
                     for f in book.figure_index())
