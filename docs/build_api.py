"""Build the API reference (HTML, from the docstrings) with pdoc: ``make docs``.

    python docs/build_api.py [OUTPUT_DIR]    (default docs/api)

Every public module of the package is documented (its public functions and classes with their
signatures, arguments, returns and units as their docstrings state them; Google-style sections).
Any warning pdoc gives (a module that fails to import, a bad docstring reference) fails the
build with exit 1: the suite runs this (tests/test_docs.py).
"""

import pkgutil
import sys
import warnings
from pathlib import Path


def public_modules() -> list[str]:
    """``amphijax`` and its public top-level modules and subpackages (pdoc recurses into these)."""
    import amphijax

    return ["amphijax"] + sorted(f"amphijax.{m.name}" for m in pkgutil.iter_modules(amphijax.__path__)
                                 if not m.name.startswith("_"))


def build(output: Path) -> list[str]:
    """Write the reference into ``output``; return pdoc's warnings (empty: a clean build)."""
    import pdoc
    import pdoc.render

    pdoc.render.configure(docformat="google", footer_text="amphijax API reference")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        pdoc.pdoc(*public_modules(), output_directory=output)
    return [str(w.message) for w in caught]


def main(argv=None) -> int:
    """Build into the directory given (default docs/api); exit code 1 on any warning."""
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent / "api"
    problems = build(out)
    for p in problems:
        print(f"warning: {p}", file=sys.stderr)
    if problems:
        print(f"docs: {len(problems)} warning(s); fix them", file=sys.stderr)
        return 1
    print(f"wrote the API reference to {out} ({len(list(out.rglob('*.html')))} pages)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
