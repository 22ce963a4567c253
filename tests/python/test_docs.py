"""The worked example in docs/python.md runs as written."""
import pathlib
import re


def test_the_worked_example_runs(capsys):
    doc = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", doc, re.S)
    assert len(blocks) == 1
    exec(compile(blocks[0], "docs/python.md", "exec"), {})
    out = capsys.readouterr().out
    assert "faces," in out and "wrong surface" in out and "walk view (256, 512, 3)" in out
    assert "plaza" in out
