"""The README's Python examples run as written (and the first prints a tiny error)."""
import contextlib
import io
import pathlib
import re

README = pathlib.Path(__file__).resolve().parents[2] / "README.md"


def python_blocks():
    return re.findall(r"```python\n(.*?)```", README.read_text(), re.S)


def test_the_readme_has_its_five_line_example_and_it_triangulates_back():
    blocks = python_blocks()
    assert len(blocks) >= 2
    first = blocks[0]
    assert len(first.strip().splitlines()) == 5
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(first, "README.md", "exec"), {})
    assert float(out.getvalue()) < 1e-6


def test_the_readme_device_example_runs_against_the_simulator():
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile("import headkit\n" + python_blocks()[1], "README.md", "exec"), {})
    assert 10 < float(out.getvalue()) < 80  # the saccade's settle time, ms
