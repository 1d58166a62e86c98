"""docs/python.md and help() say what the package does: the chunk size, every column
of the record and every field of the robot, checked against the package itself."""

import re

import pydoc

import cablestab
from conftest import ROOT

DOC = (ROOT / "docs/python.md").read_text()


def names_in(text):
    """The names in backticks of `text`, ranges such as `T1..T4` or `L0_1..L0_4` expanded."""
    names = set()
    for token in re.findall(r"`([^`]+)`", text):
        ranged = re.fullmatch(r"(\w*?)(\d)\.\.\1(\d)", token)
        if ranged:
            stem, first, last = ranged.group(1), int(ranged.group(2)), int(ranged.group(3))
            names.update(f"{stem}{i}" for i in range(first, last + 1))
        else:
            names.add(token)
    return names


def paragraph(start):
    """The paragraph of docs/python.md that begins with `start`."""
    at = DOC.index(start)
    end = DOC.find("\n\n", at)
    return DOC[at:end]


def test_the_chunk_size_is_the_package_s():
    sizes = set(re.findall(r"chunks of (\d+)", DOC))
    assert sizes == {str(cablestab.CHUNK)}


def test_the_column_list_is_the_record():
    listed = names_in(paragraph("The result has one array per column"))
    record = {c[0] for c in cablestab.COLUMNS}
    assert record <= listed, sorted(record - listed)
    # Nothing that looks like a column but is not one (a renamed or removed column).
    looks_like = {n for n in listed if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", n)}
    assert looks_like - record <= {"reason", "COLUMNS", "cablestab.COLUMNS", "columns"}, sorted(looks_like - record)


def test_the_robot_fields_are_listed_in_the_docs_and_in_help():
    fields = set(cablestab.Robot().to_dict())
    listed = names_in(paragraph("`Robot` fields:"))
    assert fields <= listed, sorted(fields - listed)
    text = pydoc.render_doc(cablestab.Robot, renderer=pydoc.plaintext)
    for field in fields:
        assert f"`{field}`" in text, field


def test_the_map_quantities_listed_are_the_ones_workspace_takes():
    listed = names_in(paragraph("`workspace` takes `cablestab map`'s quantities"))
    quantities = {"omega_s", "f_min", "max_tension", "omega_d", "margin", "speed_limit"}
    assert quantities <= listed
    for quantity in quantities:
        velocity = [1.0, 0.0, 0.0] if quantity == "speed_limit" else None
        assert quantity in cablestab.workspace(None, 10.0, 3, 3, quantity=quantity, velocity=velocity)


def test_the_plan_keywords_listed_are_its_signature():
    import inspect

    listed = names_in(paragraph("`plan` makes the fastest safe plan"))
    keywords = set(inspect.signature(cablestab.plan).parameters) - {"robot", "path"}
    assert keywords <= listed, sorted(keywords - listed)


def test_the_speed_limit_columns_listed_are_the_ones_it_returns():
    listed = names_in(paragraph("`speed_limit` gives v*"))
    result = cablestab.speed_limit(None, [[40.0, 30.0, 10.0]], [1.0, 0.0, 0.0], binding=True)
    assert set(result) <= listed, sorted(set(result) - listed)
