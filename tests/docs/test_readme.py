"""The README: its set-up commands, one copy of every section, and benchmark figures that
are the ones of their ``benchmarks/RESULTS_*.md`` files.

Figures
-------
A README block (a paragraph or a list item) that quotes benchmark figures ends with an
HTML comment, invisible where the README is rendered::

    <!-- figures: chain.verlet_1000 chain.verlet_100000 -->

naming, in the order of the figures in the block, the source of each: ``NAME.KEY`` is
the value that :data:`SOURCES` reads from ``benchmarks/RESULTS_NAME.md``. A *figure* is a
number with a decimal point or an exponent (``0.62``, ``1.32e9``, ``2e-15``), an integer
with a unit (``10×``, ``62 %``, ``1 ms``, ``4 s``), or a range of them (``0.08–0.11 s``);
numbers in code spans, in names (``m1``, ``R1``, ``7e075fc``), fractions (``3/2``) and
bare integers (``1000 beads``) are not figures. The test fails when

* a block's figures and its keys differ in number (a figure added without its source);
* a figure differs from its source by more than half a unit of its last printed digit
  (``1.5e8`` stands for 1.45e8 to 1.55e8);
* a block of the Benchmarks section, or any block that names a RESULTS file, quotes a
  figure and carries no such comment;
* a key is unknown, or its RESULTS file no longer holds the row or sentence it reads.

The same rules hold for the pages of ``docs/`` listed in :data:`PAGES`. The paper-check
counts of the README ("105 rows ... 65 reproduced, ...") are checked
against the baselines in ``paper_checks/expected_*.json``.
"""

from __future__ import annotations

import json
import re
import sys
from collections import Counter

import pytest

from tests.support import REPO

ROOT = REPO
README = ROOT / "README.md"
BENCH = ROOT / "benchmarks"


# -- the set-up commands -------------------------------------------------------------------


def test_ci_runs_the_readme_test_command():
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    command = ci[ci.index("# --- the README's test command (keep in sync with README.md) ---") + 1]
    assert command in README.read_text()


def test_readme_names_the_main_command():
    assert "pip install -e . && lwa check" in README.read_text()


# -- blocks of Markdown --------------------------------------------------------------------

_ITEM = re.compile(r"^\s*(?:[*-]|\d+\.)\s")
_ANCHOR = re.compile(r"<!--\s*figures:\s*(.*?)\s*-->", re.S)


def blocks(text: str) -> list[dict]:
    """Paragraphs and list items outside code fences, each with its section heading.

    Returns
    -------
    list of dict
        ``{"section", "line", "start", "text"}``: ``line`` is 1-based, ``start`` the
        offset of the block in ``text`` (``text[start:start + len(block text)]`` is the
        block), ``section`` the text of the last ``##`` heading above the block.
    """
    out, cur, section, fenced, pos = [], None, "", False, 0
    for no, line in enumerate(text.split("\n"), 1):
        start, pos = pos, pos + len(line) + 1  # offset of this line in text
        if line.lstrip().startswith("```"):
            fenced, cur = not fenced, None
            continue
        if fenced:
            continue
        if line.startswith("#"):
            cur = None
            if line.startswith("## "):
                section = line[3:].strip()
            continue
        if not line.strip():
            cur = None
            continue
        if cur is None or (_ITEM.match(line) and not line.lstrip().startswith("<!--")):
            cur = {"section": section, "line": no, "start": start, "text": line}
            out.append(cur)
        else:
            cur["text"] += "\n" + line
    return out


def headings(text: str) -> list[str]:
    """The heading lines (outside code fences), as written."""
    out, fenced = [], False
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
        elif not fenced and re.match(r"#{1,6} ", line):
            out.append(line.strip())
    return out


def repeated_headings(text: str) -> list[str]:
    return sorted(h for h, n in Counter(headings(text)).items() if n > 1)


def repeated_blocks(text: str, min_chars: int = 120) -> list[int]:
    """First lines of the blocks (of at least ``min_chars`` characters) that occur twice."""
    seen, out = {}, []
    for b in blocks(text):
        key = " ".join(b["text"].split())
        if len(key) < min_chars:
            continue
        if key in seen:
            out.append(b["line"])
        seen.setdefault(key, b["line"])
    return out


# -- figures -------------------------------------------------------------------------------

_NUM = r"\d+(?:\.\d+)?(?:e[+-]?\d+)?"
_FIGURE = re.compile(
    rf"(?<![\w.^])(?<!\d/)({_NUM})(?:\s?–\s?({_NUM}))?(?!\w)(\s?(?:×|%|ms|s|MB|GB)(?!\w))?"
)


def figures(block_text: str) -> list[tuple[tuple[str, ...], tuple[int, int]]]:
    """The figures of a block, in order: ``((number,) or (low, high), (start, end))``.

    ``start, end`` is the span of the figure's numbers in ``block_text``.
    """
    blank = lambda m: " " * len(m.group(0))  # noqa: E731 - keep the offsets
    text = _ANCHOR.sub(blank, block_text)
    text = re.sub(r"`[^`]*`", blank, text).replace("**", "  ")
    out = []
    for m in _FIGURE.finditer(text):
        lo, hi, unit = m.groups()
        nums = (lo,) if hi is None else (lo, hi)
        if unit or any("." in n or "e" in n for n in nums):
            if hi is not None and "e" in hi and "e" not in lo:  # 1.0–1.5e9
                nums = (lo + hi[hi.index("e") :], hi)
            out.append((nums, (m.start(1), m.end(2) if hi else m.end(1))))
    return out


def agrees(printed: str, value: float) -> bool:
    """Is ``value`` within half a unit of the last digit of ``printed``?"""
    mantissa, _, exponent = printed.partition("e")
    decimals = len(mantissa.partition(".")[2])
    half = 0.5 * 10.0 ** (int(exponent or 0) - decimals)
    return abs(float(printed) - value) <= half * (1 + 1e-9)


def _results(name: str) -> str:
    return (BENCH / f"RESULTS_{name}.md").read_text()


def _find(name: str, pattern: str, group: int = 1) -> float:
    m = re.search(pattern, _results(name), re.S)
    if m is None:
        raise LookupError(f"RESULTS_{name}.md has no match for {pattern!r}")
    return float(m.group(group))


def _table(name: str, heading: str) -> tuple[list[str], list[list[str]]]:
    """Header and rows of the first Markdown table after the heading starting ``heading``."""
    lines = _results(name).splitlines()
    try:
        start = next(i for i, s in enumerate(lines) if s.startswith("#") and heading in s)
    except StopIteration:
        raise LookupError(f"RESULTS_{name}.md has no heading {heading!r}") from None
    rows = []
    for s in lines[start + 1 :]:
        if s.startswith("#"):
            break
        if s.startswith("|"):
            rows.append([c.strip() for c in s.strip().strip("|").split("|")])
        elif rows:
            break
    if len(rows) < 3:
        raise LookupError(f"RESULTS_{name}.md: no table under {heading!r}")
    return rows[0], rows[2:]


def _cell(name: str, heading: str, row: tuple[str, ...], column: str) -> float:
    """The cell in ``column`` of the row whose first cells are ``row``."""
    header, rows = _table(name, heading)
    j = header.index(column)
    hits = [r for r in rows if tuple(r[: len(row)]) == row]
    if len(hits) != 1:
        raise LookupError(f"RESULTS_{name}.md, {heading!r}: {len(hits)} rows {row}")
    return float(re.match(r"[-+\d.e]+", hits[0][j]).group(0))


def _kernel_range() -> tuple[float, float]:
    header, rows = _table("chain", "## Kernels")
    return _span(float(r[header.index(c)]) for r in rows for c in ("new verlet", "new bm4"))


def _span(values) -> tuple[float, float]:
    values = list(values)
    return min(values), max(values)


def _runs(*row: str) -> tuple[float, float]:
    """Smallest and largest of the runs ("all (s)") of a row of the compare command table."""
    header, rows = _table("compare", "## The command")
    (hit,) = [r for r in rows if tuple(r[: len(row)]) == row]
    return _span(float(x) for x in re.findall(r"[\d.]+", hit[header.index("all (s)")]))


def _second_coeffs() -> list[float]:
    """The "second" times of the ``lwa coeffs`` table of RESULTS_symbolic.md."""
    header, rows = _table("symbolic", "## `lwa coeffs`")
    return [float(r[header.index("second [s]")]) for r in rows]


_K = "## Kernels"
_EV = "## Event refinement when no event"
_ACC = "## Marginal cost at equal accuracy"
_PEAK = "## Every bead's peak"
_CMD = "## The command"
_DER = "## `derive(k, N"
_FIRST = "## A first `derive"
_BASE = "baseline @ 54205c7"
_LWA_DEFAULTS = "lwa defaults (bm4, refinements, every 3 steps recorded)"

#: ``NAME.KEY`` -> a function giving the value (or the ``(low, high)`` range) of that
#: figure in ``benchmarks/RESULTS_NAME.md``.
SOURCES = {
    # RESULTS_chain.md
    "chain.kernel_range": _kernel_range,
    "chain.verlet_1000": lambda: _cell("chain", _K, ("1000",), "new verlet"),
    "chain.verlet_100000": lambda: _cell("chain", _K, ("100000",), "new verlet"),
    "chain.bm4_fused_1000": lambda: _cell("chain", _K, ("1000",), "new bm4 / fused"),
    "chain.bm4_fused_100000": lambda: _cell("chain", _K, ("100000",), "new bm4 / fused"),
    "chain.numpy_1000": lambda: _cell("chain", _K, ("1000",), "numpy verlet"),
    "chain.numpy_100000": lambda: _cell("chain", _K, ("100000",), "numpy verlet"),
    "chain.event_bm4_1000": lambda: _cell("chain", _EV, ("1000",), "new bm4"),
    "chain.event_bm4_100000": lambda: _cell("chain", _EV, ("100000",), "new bm4"),
    "chain.event_verlet_1000": lambda: _cell("chain", _EV, ("1000",), "new verlet"),
    "chain.event_verlet_100000": lambda: _cell("chain", _EV, ("100000",), "new verlet"),
    "chain.struck_1000_ms": lambda: _find("chain", r"marginal cost ([\d.]+) ms per simulated"),
    "chain.million_duration_ms": lambda: _find("chain", r"10\^6 beads, (\d+) ms"),
    "chain.million_s": lambda: _find("chain", r"10\^6 beads, \d+ ms, [^:]*: ([\d.]+) s"),
    "chain.million_gb": lambda: _find("chain", r"10\^6 beads.*?peak memory ([\d.]+) GB"),
    # RESULTS_simulate.md
    "simulate.numpy_dt_factor": lambda: (
        _find("simulate", r"lwa's dt = ([\d.e+-]+) s")
        / _find("simulate", r"numpy Verlet reaches lwa's error at dt = ([\d.e+-]+) s")
    ),
    "simulate.default_error": lambda: _cell("simulate", _ACC, (_LWA_DEFAULTS,), "error"),
    "simulate.numpy_equal_accuracy": lambda: _find(
        "simulate", r"numpy Verlet reaches lwa's error.*?\*\*([\d.]+)x\*\* lwa's"
    ),
    "simulate.lwa_cost": lambda: _cell(
        "simulate", _ACC, (_LWA_DEFAULTS,), "cost (ms per simulated ms)"
    ),
    "simulate.numpy_refinement_off": lambda: _find(
        "simulate", r"refinement off \(error [^)]*\) the same numpy Verlet costs ([\d.]+)x"
    ),
    "simulate.measurement_share": lambda: _find("simulate", r"\*\*([\d.]+)x\*\* the integration"),
    "simulate.fixed_cost": lambda: _find("simulate", r"\*\*([\d.]+) s above numpy\*\*"),
    "simulate.lammps_force": lambda: max(
        _find("simulate", r"A delta\^\(3/2\) - 1 = ([\d.e+-]+), ([\d.e+-]+)", g) for g in (1, 2)
    ),
    "simulate.lammps_du": lambda: _cell(
        "simulate", "## LAMMPS", ("verlet, no refinement (0.80 ms, contact 30)",), "max abs du (m)"
    ),
    "simulate.lammps_du_rel": lambda: _cell(
        "simulate", "## LAMMPS", ("verlet, no refinement (0.80 ms, contact 30)",), "max du / max u"
    ),
    "simulate.lammps_verlet": lambda: _find(
        "simulate", r"lwa's defaults cost [\d.]+ ms \(\*\*([\d.]+)x\*\* faster\)"
    ),
    "simulate.lammps_verlet_refined": lambda: _find(
        "simulate", r"with the event refinement turned on [\d.]+ ms \(([\d.]+)x\)"
    ),
    "simulate.lammps_bm4": lambda: _find("simulate", r"lwa defaults [\d.]+ ms \(\*\*([\d.]+)x\*\*"),
    "simulate.lammps_dt_factor": lambda: (
        _find("simulate", r"lwa's dt = ([\d.e+-]+) s")
        / _find("simulate", r"LAMMPS's method reaches lwa's default error .*? at dt = ([\d.e+-]+)")
    ),
    "simulate.lammps_equal_accuracy": lambda: _find(
        "simulate", r"where LAMMPS would cost .*?\*\*([\d.]+)x\*\* lwa's defaults"
    ),
    # RESULTS_stream.md
    "stream.stream_mb_1000": lambda: _cell("stream", _PEAK, ("1000",), "stream: peak memory (MB)"),
    "stream.full_mb_1000": lambda: _cell("stream", _PEAK, ("1000",), "full: peak memory (MB)"),
    "stream.bm4_every_10": lambda: _cell(
        "stream", "# Streamed peaks", ("1000", "bm4", "10"), "stream / plain"
    ),
    # RESULTS_compare.md
    "compare.cold": lambda: _cell("compare", _CMD, ("this tree", "all", "cold"), "best wall (s)"),
    "compare.cold_runs": lambda: _runs("this tree", "all", "cold"),
    "compare.baseline_cold": lambda: _cell(
        "compare", _CMD, (_BASE, "all", "cold"), "best wall (s)"
    ),
    "compare.speedup": lambda: (
        _cell("compare", _CMD, (_BASE, "all", "cold"), "best wall (s)")
        / _cell("compare", _CMD, ("this tree", "all", "cold"), "best wall (s)")
    ),
    "compare.warm": lambda: _cell("compare", _CMD, ("this tree", "all", "warm"), "best wall (s)"),
    "compare.cold_without_exact": lambda: _cell(
        "compare", _CMD, ("this tree", "m1,m2,sum,twofield,pade", "cold"), "best wall (s)"
    ),
    "compare.worker_ms_per_run": lambda: _cell(
        "compare", "## Worker time", ("new",), "per run (ms)"
    ),
    "compare.integration_new": lambda: _find("compare", r"integration old \d+%, new (\d+)%"),
    "compare.integration_old": lambda: _find("compare", r"integration old (\d+)%"),
    # RESULTS_symbolic.md
    "symbolic.k4": lambda: _cell("symbolic", _DER, ("k", "4"), "now [s]"),
    "symbolic.k6": lambda: _cell("symbolic", _DER, ("k", "6"), "now [s]"),
    "symbolic.k8": lambda: _cell("symbolic", _DER, ("k", "8"), "now [s]"),
    "symbolic.k4_previous": lambda: _cell("symbolic", _DER, ("k", "4"), "previous [s]"),
    "symbolic.k6_previous": lambda: _cell("symbolic", _DER, ("k", "6"), "previous [s]"),
    "symbolic.k8_previous": lambda: _cell("symbolic", _DER, ("k", "8"), "previous [s]"),
    "symbolic.k32_4": lambda: _cell("symbolic", _DER, ("3/2", "4"), "now [s]"),
    "symbolic.k73_4": lambda: _cell("symbolic", _DER, ("7/3", "4"), "now [s]"),
    "symbolic.k32_4_previous": lambda: _cell("symbolic", _DER, ("3/2", "4"), "previous [s]"),
    "symbolic.k73_4_previous": lambda: _cell("symbolic", _DER, ("7/3", "4"), "previous [s]"),
    "symbolic.first_k": lambda: _cell("symbolic", _FIRST, ("k", "derived"), "derive [s]"),
    "symbolic.first_73": lambda: _cell("symbolic", _FIRST, ("7/3", "derived"), "derive [s]"),
    "symbolic.second_coeffs": lambda: max(_second_coeffs()),
    "symbolic.import_numpy": lambda: _find("symbolic", r'`python -c "import numpy"` ([\d.]+) s'),
    "symbolic.beta_rate": lambda: _find("symbolic", r"`lwa.theory.beta`: ([\d.e+]+) evaluations"),
}


def figure_problems(text: str) -> list[str]:
    """Every disagreement of the figures of ``text`` (a README or a page of ``docs/``)
    with :data:`SOURCES`."""
    problems = []
    for b in blocks(text):
        where = f"README line {b['line']}"
        keys = " ".join(_ANCHOR.findall(b["text"])).split()
        figs = [f for f, _ in figures(b["text"])]
        shown = ["–".join(f) for f in figs]
        if not keys:
            if figs and (b["section"] == "Benchmarks" or "RESULTS_" in b["text"]):
                problems.append(f"{where}: figures {shown} and no <!-- figures: ... --> comment")
            continue
        if len(keys) != len(figs):
            problems.append(f"{where}: {len(figs)} figures {shown}, {len(keys)} keys {keys}")
            continue
        for fig, key in zip(figs, keys):
            if key not in SOURCES:
                problems.append(f"{where}: unknown key {key!r} (tests/docs/test_readme.py SOURCES)")
                continue
            try:
                value = SOURCES[key]()
            except (LookupError, ValueError, AttributeError) as exc:
                problems.append(f"{where}: {key}: {exc}")
                continue
            values = value if isinstance(value, tuple) else (value,)
            if len(values) != len(fig) or not all(map(agrees, fig, values)):
                problems.append(f"{where}: README {'–'.join(fig)}, RESULTS {key} = {value}")
    return problems


def used_keys(text: str) -> list[str]:
    return [k for b in blocks(text) for k in " ".join(_ANCHOR.findall(b["text"])).split()]


def test_readme_repeats_no_heading():
    assert repeated_headings(README.read_text()) == []


def test_readme_repeats_no_paragraph():
    assert repeated_blocks(README.read_text()) == []


#: Pages that quote benchmark figures under the same rules as the README.
PAGES = [README, ROOT / "docs" / "clusters.md", ROOT / "docs" / "paper_checks.md"]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_figure_is_the_one_of_its_results_file(page):
    assert figure_problems(page.read_text()) == []


def test_every_source_is_quoted():
    # no key is defined and left unused (a figure removed from a page without its key,
    # or a key misspelt in a page, shows here or in the test above)
    used = {k for page in PAGES for k in used_keys(page.read_text())}
    assert sorted(set(SOURCES) - used) == []


# -- the checks above fail when they should ------------------------------------------------


def _section(text: str, heading: str) -> str:
    start = text.index(heading)
    end = text.find("\n## ", start + 1)
    return text[start : end if end >= 0 else len(text)]


@pytest.mark.parametrize("heading", ["## Benchmarks", "## Command line", "## Python API"])
def test_a_repeated_section_is_found(heading):
    text = README.read_text()
    doubled = text + "\n" + _section(text, heading)
    assert heading in repeated_headings(doubled)
    assert repeated_blocks(doubled)


def test_a_repeated_paragraph_without_its_heading_is_found():
    text = README.read_text()
    para = next(b["text"] for b in blocks(text) if len(b["text"]) > 300)
    assert repeated_blocks(text.replace("## Layout", para + "\n\n## Layout")) != []


def _changed(printed: str) -> str:
    """``printed`` with its last digit moved by 2 (9 -> 1, 8 -> 0)."""
    mantissa, e, exponent = printed.partition("e")
    digit = str((int(mantissa[-1]) + 2) % 10)
    return mantissa[:-1] + digit + e + exponent


def test_every_changed_figure_is_found():
    text = README.read_text()
    cases = 0
    for b in blocks(text):
        if not _ANCHOR.search(b["text"]):
            continue
        for nums, (_, e) in figures(b["text"]):
            # change the last number of the figure (the high end of a range)
            i = b["start"] + e - len(nums[-1])
            old = text[i : b["start"] + e]
            assert old == nums[-1]
            changed = text[:i] + _changed(old) + text[b["start"] + e :]
            problems = figure_problems(changed)
            assert len(problems) == 1 and f"line {b['line']}" in problems[0], (old, problems)
            cases += 1
    assert cases >= 50


def test_a_changed_results_file_is_found(monkeypatch):
    original = _results

    now = float(re.search(r"([\d.]+) s, peak memory", original("chain")).group(1))
    changed = round(now + 1.5, 1)

    def results(name):
        text = original(name)
        if name != "chain":
            return text
        return re.sub(r"[\d.]+ s, peak memory", f"{changed} s, peak memory", text, count=1)

    monkeypatch.setattr(sys.modules[__name__], "_results", results, raising=True)
    problems = figure_problems(README.read_text())
    assert len(problems) == 1 and f"chain.million_s = {changed}" in problems[0], problems


def test_an_unsourced_figure_is_found():
    text = README.read_text()
    # a figure added to a block with keys
    block = next(b for b in blocks(text) if "chain.million_s" in b["text"])
    end = block["start"] + block["text"].index("<!--")
    added = text[:end] + "A run takes 3.3 s.\n" + text[end:]
    assert any("keys" in p for p in figure_problems(added))
    # a new Benchmarks bullet without its comment
    new = text.replace("\n## Layout", "* `bench_x.py` runs in 1.5 s.\n\n## Layout")
    assert any("no <!-- figures" in p for p in figure_problems(new))


def test_a_vanished_results_row_is_reported(monkeypatch):
    original = _results
    monkeypatch.setattr(
        sys.modules[__name__],
        "_results",
        lambda name: (
            original(name).replace("| 1000 |", "| 999 |") if name == "chain" else original(name)
        ),
    )
    problems = figure_problems(README.read_text())
    assert any("0 rows ('1000',)" in p for p in problems), problems


# -- the paper-check counts ----------------------------------------------------------------


def check_counts() -> dict:
    """Verdict counts of the full and the quick ``lwa check``, from the baselines."""
    from paper_checks.expected import BASELINE, BASELINE_LONG
    from paper_checks.runner import load_sections

    quick = json.loads(BASELINE.read_text())
    full = quick | json.loads(BASELINE_LONG.read_text())
    registry = load_sections()

    def count(rows):
        c = Counter(r["verdict"] for r in rows.values())
        return c["reproduced"], c["not reproduced"], c["not checkable"]

    return {
        "rows": len(full),
        "full": count(full),
        "quick": count(quick),
        "long": sum(registry[i][0].long for i in full),
        "inconsistencies": sum(registry[i][0].kind == "inconsistency" for i in full),
    }


def test_the_paper_check_counts_are_those_of_the_baselines():
    c = check_counts()
    r, n, u = c["full"]
    readme = " ".join(README.read_text().split())
    assert f"{c['rows']} rows, each with" in readme
    assert f"**{r} reproduced, {n} not reproduced, {u} not checkable**, including " in readme
    assert f"including {c['inconsistencies']} inconsistencies" in readme
    page = " ".join((ROOT / "docs" / "paper_checks.md").read_text().split())
    assert (
        f"Full run: **{r} reproduced, {n} not reproduced, {u} not checkable**, over "
        f"{c['rows']} rows, {c['inconsistencies']} of which" in page
    )
    q = c["quick"]
    assert f"Quick run: {q[0]} / {q[1]} / {q[2]}, of which {c['long']} rows" in page
