"""No result number is typed into a notebook's markdown: every number the prose quotes is computed.

A markdown cell may quote a number only if it is a thesis quotation or input (it occurs in a transcribed
table of ``data/thesis/``, read through :mod:`bitlab.data`), a stated model input (a constant of
:mod:`bitlab.defaults` or of the modules that define the converged and physical models, read here, not
retyped), or a small count or ordinal (an integer of at most 10 not followed by a unit). Everything else
(a reduction, an energy, a spread of seeds, a frequency found by bitlab) must come from a code cell whose
output is generated from the results (``Markdown(...)`` of a :mod:`bitlab.thesis` function), or the prose
must point to the table or figure that shows it.

Stripped before the scan: LaTeX, code spans and fences, link targets, HTML comments, the header's
"**Runtime:**" (the runtimes come from ``notebooks/runtimes.json``) and "**Thesis sections:**" parts,
years and citations, the names of standards, and structural references (table, figure, equation,
section, chapter and notebook numbers). Alt texts (``*Alt text:*`` paragraphs) are generated from the
figures' data and checked by the figure tests; they are skipped here.
"""
from __future__ import annotations

import json
import re

import pytest

from bitlab import data, defaults, paths

NOTEBOOKS = sorted(paths.NOTEBOOKS.glob("*.ipynb"))

_REF_WORDS = (r"Tables?|Figs?\.|Figures?|[Ee]qs?\.|[Ee]quations?|[Ss]ections?|Ch\.|[Cc]hapters?|[Aa]ppendix|"
              r"[Nn]otebooks?|cells?|ISO|ANSI/ABMA|ABMA|ANSI|DIN|Python|[Pp]apermill|nbformat")
_REF_NUM = r"\d+(?:[.\-–]\d+)*[a-z]?"
_REF_JOIN = r"(?:\s*(?:,|and|or|to|-|–|\.\.\.|&)\s*"
#: A keyword followed by a list of reference numbers: "Table 6-9", "eqs. 3-1 to 3-8", "sections 5.2-5.6 and 6".
STRUCTURAL = re.compile(rf"\b(?:{_REF_WORDS})\s*{_REF_NUM}{_REF_JOIN}{_REF_NUM})*")
#: Mode numbers (ordinals): "modes 1 and 9", "mode 2".
MODE_REF = re.compile(r"\b[Mm]odes? \d{1,2}(?:\s*(?:,|and|to|-|–)\s*\d{1,2})*\b(?![.\d])")
NUMBER = re.compile(r"(?<![\w.,/-])-?\d{1,3}(?:,\d{3})+(?:\.\d+)?(?![\w])|(?<![\w.,/])[-+−]?\d+(?:\.\d+)?")
UNIT = re.compile(r"\s*(?:%|°|Hz|kHz|rpm|ms|s\b|h\b|J\b|N\b|kN|MPa|GPa|mm|m\b|lbf|kg|pp\b|points?\b|deg|"
                  r"degrees|x\b|×|times\b|inch|in\.|px\b)")


def _strip(source: str) -> str:
    """The prose of a markdown cell, without what may hold a number that is not a result."""
    text = re.sub(r"<!--.*?-->", " ", source, flags=re.S)
    text = re.sub(r"```.*?```", " ", text, flags=re.S)
    text = re.sub(r"\$\$.*?\$\$", " ", text, flags=re.S)
    text = re.sub(r"\$[^$]*\$", " ", text)
    text = re.sub(r"`[^`]*`", " ", text)
    text = re.sub(r"\]\([^)]*\)", "]", text)                       # link targets
    text = re.sub(r"https?://\S+", " ", text)
    text = "\n".join(p for p in text.split("\n") if not p.lstrip().startswith("*Alt text:*"))
    text = re.sub(r"\*\*Runtime:\*\*[^·\n]*", " ", text)
    text = re.sub(r"\*\*Thesis sections?:\*\*[^·\n]*", " ", text)
    text = re.sub(r"\*\*Notebook [0-9a-z]+\*\*", " ", text)
    text = re.sub(r"\([A-Z][^()]*?,?\s(?:19|20)\d\d[a-z]?\)|\b(?:19|20)\d\d[a-z]?\b", " ", text)   # citations, years
    text = re.sub(r"^(#+)\s*\d+(?:\.\d+)*\.?(?:\s*[–-]\s*\d+(?:\.\d+)*)?\s", r"\1 ", text, flags=re.M)  # "## 3.4 – 3.5 ..."
    text = re.sub(r"\*\*(?:Table|Figure) [\d.]+\*\*", " ", text)
    return MODE_REF.sub(" ", STRUCTURAL.sub(" ", text))


def _numbers_of(frame) -> set[float]:
    out = set()
    for column in frame.columns:
        for cell in [column, *frame[column].tolist()]:
            for token in re.findall(r"\d+(?:\.\d+)?", str(cell).replace(",", "")):
                out.add(round(float(token), 9))
    return out


def allowed_numbers() -> set[float]:
    """Thesis quotations and inputs (``data/thesis/``) and the stated model inputs, as floats."""
    from bitlab.bearings.formulas import ISO76_STRESS_PA
    from bitlab.thesis.chapter11 import FINE_MESHES
    from bitlab.thesis.converged import CONVERGED_ELEMENTS
    from bitlab.thesis.physical_study import DEPTHS_MM, SCATTER_LEVELS
    from bitlab.thesis.search_evidence import TOLERANCE_PP
    from bitlab.vibration.physical import PHYSICAL_ELEMENTS

    out = set()
    for csv in sorted(paths.THESIS_DATA.glob("*.csv")):
        out |= _numbers_of(data.read_csv(csv, dtype=str))
    inputs = [defaults.DEFAULT_MIN_GAP_DEG, defaults.REQUIRED_LIFE_H, defaults.BEARING_BIT_RPM,
              defaults.DEFAULT_CONE_TO_BIT_RATIO, defaults.DEFAULT_DAMPING_RATIO,
              100 * defaults.DEFAULT_DAMPING_RATIO,
              defaults.DEFAULT_CONE_TO_BIT_RATIO * defaults.BEARING_BIT_RPM,     # the cone's rev/min at Table 8-5's speed
              len(data.load_table("6-2-to-6-11_reductions")),                  # the thesis's 24 optimisations
              ISO76_STRESS_PA / 1e6,                                            # the stress that defines ISO 76's C0, MPa
              TOLERANCE_PP,                                                     # the seed-agreement target, pp
              CONVERGED_ELEMENTS, max(FINE_MESHES), min(FINE_MESHES), *PHYSICAL_ELEMENTS.values(),
              *DEPTHS_MM, *(100 * s for s in SCATTER_LEVELS)]
    return out | {round(float(v), 9) for v in inputs}


ALLOWED = allowed_numbers()


def typed_numbers(source: str) -> list[str]:
    """The numbers of a markdown cell's prose that are neither thesis numbers, stated inputs nor small counts."""
    text = _strip(source)
    bad = []
    for m in NUMBER.finditer(text):
        token = m.group(0).replace(",", "").replace("−", "-").lstrip("+")
        value = abs(float(token))
        if round(value, 9) in ALLOWED:
            continue
        if "." not in token and value <= 10 and not UNIT.match(text, m.end()):
            continue                                             # a count or an ordinal
        bad.append(m.group(0))
    return bad


def test_the_scanner_strips_references_and_keeps_results():
    assert typed_numbers("See Table 6-9, eqs. 3-1 to 3-8 and sections 5.2-5.6 (Brakel, 1986).") == []
    assert typed_numbers("**Thesis sections:** 2.2.5 (damping, eqs. 2-1, 2-2) · **Runtime:** about 3 s") == []
    assert typed_numbers("Code `x = 3.14159`, maths $a = 0.37$, [a link](../figures/06_a_4.svg).") == []
    assert typed_numbers("The optimum cuts the energy by 62.3 % at 17.25 Hz.") == ["62.3", "17.25"]
    big = next(k for k in range(11, 1000) if float(k) not in ALLOWED)
    assert typed_numbers(f"Three seeds and 4 starts; {big} starts.") == [str(big)]    # a count of at most 10 passes
    assert UNIT.match(" s.") and UNIT.match(" %") and not UNIT.match(" starts")       # "7 s" is a quantity


def test_the_allowed_numbers_are_read_not_typed():
    assert {defaults.DEFAULT_MIN_GAP_DEG, 100 * defaults.DEFAULT_DAMPING_RATIO, defaults.REQUIRED_LIFE_H} <= ALLOWED
    assert {2625.0, 84.0, 65.0, 24.0} <= ALLOWED             # Table 8-5's hours, chapter 11's example, Brakel, cases
    assert 62.3 not in ALLOWED and 1820.0 not in ALLOWED
    assert typed_numbers("the 9 degree gap, 1 % damping, the 200-hour life") == []


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_no_result_number_is_typed_into_markdown(path):
    cells = json.loads(path.read_text())["cells"]
    found = [(i, typed_numbers("".join(c["source"]))) for i, c in enumerate(cells) if c["cell_type"] == "markdown"]
    found = [(i, bad) for i, bad in found if bad]
    assert not found, f"{path.name}: typed numbers (markdown cell index, numbers): {found}; generate the text " \
                      "from the results (a Markdown output of a bitlab.thesis function) or point to the table"
