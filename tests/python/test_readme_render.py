"""The README's variables table renders as a table: a CommonMark + GFM-table renderer
(markdown-it-py) turns it into HTML whose every row has the header's eight cells, and min, max and
description reach the rendered cells with the values of modelDescription.xml."""

import math
from html.parser import HTMLParser

from markdown_it import MarkdownIt

HEADER = ["name", "causality", "type", "start", "unit", "min", "max", "description"]


class Tables(HTMLParser):
    """Collects every <table> as a list of rows, each row a list of cell texts."""

    def __init__(self):
        super().__init__()
        self.tables = []
        self._cell = None

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.tables.append([])
        elif tag == "tr":
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self._cell = []

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self.tables[-1][-1].append("".join(self._cell).strip())
            self._cell = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def rendered_variables_table(repo_root):
    html = MarkdownIt("commonmark").enable("table").render((repo_root / "README.md").read_text(encoding="utf-8"))
    parser = Tables()
    parser.feed(html)
    found = [t for t in parser.tables if t and t[0][:1] == ["name"] and "description" in t[0]]
    assert len(found) == 1, f"{len(found)} rendered variables tables"
    return found[0]


def number(text):
    return float(text.replace("−", "-"))


def test_every_rendered_row_has_the_header_cells(repo_root):
    table = rendered_variables_table(repo_root)
    assert table[0] == HEADER
    assert len(table) > 50, f"only {len(table) - 1} rows rendered"
    for row in table[1:]:
        assert len(row) == len(HEADER), f"row {row[:1]} has {len(row)} cells"


def test_min_max_and_description_come_through(repo_root, model_description):
    table = rendered_variables_table(repo_root)
    rows = {r[0]: dict(zip(HEADER, r)) for r in table[1:]}
    variables = {v.name: v for v in model_description.modelVariables}
    assert set(rows) == set(variables), "README rows and modelDescription.xml variables differ"
    with_bounds = 0
    for name, v in variables.items():
        row = rows[name]
        assert row["description"] == v.description, name
        for key in ("min", "max"):
            declared = getattr(v, key, None)
            if declared is None:
                continue
            with_bounds += 1
            assert math.isclose(number(row[key]), float(declared), rel_tol=1e-12), f"{name}.{key}: {row[key]!r}"
    assert with_bounds > 10
