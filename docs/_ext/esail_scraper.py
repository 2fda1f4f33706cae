"""A sphinx-gallery image scraper for figures made without pyplot.

The plot functions of esail_ocp build :class:`matplotlib.figure.Figure` objects directly (so that
they work on any backend and are not kept alive by pyplot), which the stock ``"matplotlib"``
scraper, reading ``pyplot``'s figure list, never sees.  This one looks for such figures among the
example's variables after each code block, and saves each once.
"""

from __future__ import annotations

from matplotlib.figure import Figure
from sphinx_gallery.scrapers import figure_rst

_SEEN = "_esail_gallery_scraped"


def figure_scraper(block, block_vars, gallery_conf, **kwargs) -> str:
    """Save the example's new pyplot-free figures; return the reST that shows them."""
    paths = []
    namespace = block_vars.get("example_globals") or {}
    for value in list(namespace.values()):
        if not isinstance(value, Figure) or getattr(value, _SEEN, False):
            continue
        if getattr(value.canvas, "manager", None) is not None:  # a pyplot figure: the matplotlib scraper's
            continue
        path = next(block_vars["image_path_iterator"])
        value.savefig(path, dpi=110, bbox_inches="tight")
        setattr(value, _SEEN, True)
        paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"])
