"""The public helpers of the modules split off by job (the ISO formulas, the notebook links) compute what they
say."""
import numpy as np
import pytest

import bitlab
from bitlab import paths
from bitlab.bearings import formulas
from bitlab.runs import links


def test_check_contact_angle_deg_accepts_the_open_interval_only():
    assert formulas.check_contact_angle_deg("cup_angle_deg", 17.5) == 17.5
    for bad in (0.0, 90.0, -3.0, 120.0):
        with pytest.raises(ValueError, match="cup_angle_deg"):
            formulas.check_contact_angle_deg("cup_angle_deg", bad)


def test_rating_formulas_against_closed_forms():
    # eq. 8-5 and eq. 8-3 by hand
    assert formulas.life_mrev(2.0e5, 1.0e5) == pytest.approx(2.0 ** (10 / 3), rel=1e-15)
    assert formulas.stribeck_radial_roller_load_n(1000.0, 20, 60.0) == pytest.approx(5 * 1000.0 / (20 * 0.5))


def test_notebook_files_and_numbers():
    files = links.notebook_files()
    assert files == sorted(files) and files, files
    assert all(p.parent == paths.NOTEBOOKS and p.name[:2].isdigit() for p in files)
    numbers = links.number_to_file()
    assert numbers == {p.name.split("-", 1)[0]: p.name for p in files}
    assert numbers["07"] == "07-bearing-design-criteria.ipynb"


def test_site_links_rewrite_repository_links():
    text = ("[a](../notebooks/06-opt.ipynb#s), [b](./05a-run.ipynb), <a href=\"07-x.ipynb\">c</a>, "
            "![f](../figures/fig_1.svg), [r](../README.md), [n](../book/nomenclature.md)")
    assert links.site_links(text) == ("[a](06-opt.html#s), [b](05a-run.html), <a href=\"07-x.html\">c</a>, "
                                      "![f](figures/fig_1.svg), [r](readme.html), [n](nomenclature.html)")
    assert set(links.SITE_PAGES.values()) == {"readme.html", "references.html", "nomenclature.html"}
