"""Each parameter is described once, in its native table: the typing stub, the
property docstrings and the docs pages must say what the table says."""

import pathlib
import re
import sys

import pytest

from mocaplabel import _core
from mocaplabel.labeling import label_points, make_params, params_markdown

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import param_docs  # noqa: E402

STRUCTS = [_core.RobustParams, _core.SomParams]


@pytest.mark.parametrize("cls", STRUCTS, ids=lambda c: c.__name__)
def test_the_stub_lists_each_parameter_with_its_type_and_default(cls):
    stub = (ROOT / "native" / "python" / "mocaplabel" / "_core.pyi").read_text()
    block = re.search(rf"# <params {cls.__name__}>[^\n]*\n(.*?)\n\s*# </params>", stub, re.S)
    assert block, f"_core.pyi has no <params {cls.__name__}> block"
    lines = [re.fullmatch(r"\s*(\w+): (\w+)  # default (.+)", line) for line in block.group(1).splitlines()]
    assert all(lines), "every line of the block is `name: type  # default value`"
    assert [m.groups() for m in lines] == [(r["name"], r["type"], repr(r["default"])) for r in cls.table()]


@pytest.mark.parametrize("cls", STRUCTS, ids=lambda c: c.__name__)
def test_defaults_lie_in_their_ranges_and_docstrings_say_both(cls):
    params = cls()
    for row in cls.table():
        default = getattr(params, row["name"])
        assert default == row["default"] and type(default).__name__ == row["type"]
        if row["type"] != "bool":
            low_ok = default > row["min"] if row["min_open"] else default >= row["min"]
            high_ok = default < row["max"] if row["max_open"] else default <= row["max"]
            assert low_ok and high_ok, row
        doc = getattr(cls, row["name"]).__doc__
        assert f"default {row['default']!r}" in doc and row["range"] in doc and row["help"] in doc


@pytest.mark.parametrize("method", ["robust", "som"])
def test_the_docs_carry_the_native_table(method):
    documented = param_docs.documented_table(method)
    assert documented is not None, f"{param_docs.PAGES[method]} has no parameter table region"
    assert documented == params_markdown(method), "run tools/param_docs.py to rewrite the docs table"


@pytest.mark.parametrize("method", ["robust", "som"])
def test_a_value_outside_its_range_is_refused_naming_the_range(method):
    row = next(r for r in type(make_params(method)).table() if r["type"] == "float")
    outside = row["min"] - 1.0
    walk = pytest.importorskip("mocaplabel.synthetic").make_take("paper", frames=5, rate=60.0, seed=1)
    with pytest.raises(ValueError, match=re.escape(f"{row['name']} = ") + ".*" + re.escape(row["range"])):
        label_points(walk.model, walk.truth, method=method, params={row["name"]: outside})


def test_keyword_construction_and_unknown_names():
    assert _core.SomParams(epsilon=0.06).epsilon == 0.06 and _core.RobustParams(track_gate=0.05).track_gate == 0.05
    with pytest.raises(ValueError, match="unknown parameter 'no_such'"):
        _core.RobustParams(no_such=1)
    assert "track_gate=0.06" in repr(_core.RobustParams())
