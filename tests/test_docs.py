"""``make docs``: the API reference builds from the docstrings without a warning, with a page
for every public module, and the documented entry points are on it."""

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _builder():
    spec = importlib.util.spec_from_file_location("build_api", ROOT / "docs" / "build_api.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_api_reference_builds_without_warnings(tmp_path):
    b = _builder()
    assert b.build(tmp_path) == []
    for name in b.public_modules():  # a page per public module (packages: an index page)
        parts = name.split(".")
        page = tmp_path.joinpath(*parts[:-1], parts[-1] + ".html")
        assert page.exists(), page
    top = (tmp_path / "amphijax.html").read_text(encoding="utf-8")
    assert "def takeoff" in top or "takeoff" in top
    solve = (tmp_path / "amphijax" / "solve.html").read_text(encoding="utf-8")
    assert "simulate" in solve and "Returns" in (tmp_path / "amphijax" / "sensitivity.html").read_text(encoding="utf-8")


def test_a_warning_fails_the_build(tmp_path, monkeypatch):
    """The check can fail: a module given twice makes pdoc warn."""
    b = _builder()
    mods = b.public_modules()
    monkeypatch.setattr(b, "public_modules", lambda: mods + ["amphijax.hydro.wake"])
    assert b.build(tmp_path)
