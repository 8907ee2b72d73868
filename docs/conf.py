"""Sphinx configuration of the quartercar documentation: ``make docs``.

``make docs`` runs ``sphinx-build -W --keep-going -b html docs docs/_build/html``
with the optional extra ``docs`` installed. The API reference is autodoc with
autosummary's stubs in ``docs/api/``, the docstrings read by numpydoc; the
gallery executes ``examples/gallery/plot_*.py`` into ``docs/auto_examples/``;
myst-parser reads the Markdown pages (``paper.md``, ``interface.md``).
"""

from importlib.metadata import version

from sphinx.util.docstrings import prepare_docstring

project = "quartercar"
release = version("quartercar")
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
templates_path = ["_templates"]
exclude_patterns = ["_build"]

# the API reference: one page per module (docs/api/, written at every build)
autosummary_generate = True
autosummary_ignore_module_all = False  # a module with __all__ documents those names
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the numpydoc sections give the types
numpydoc_show_class_members = False  # autodoc documents the members (module.rst)

# the Markdown pages: $...$ and $$...$$ as math, like GitHub renders them
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3

sphinx_gallery_conf = {
    "examples_dirs": "../examples/gallery",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "abort_on_example_error": True,
    "run_stale_examples": True,  # every build runs them: the figures of today's code
}

html_theme = "alabaster"
html_theme_options = {"page_width": "1160px"}  # room for 92-character code lines
html_title = f"quartercar {release}"
html_show_copyright = False  # pyproject.toml names no author


def _data_signature(app, what, name, obj, options, signature, return_annotation):
    """Data has no signature: ``(None, None)`` keeps it so. numpydoc's hook would make one
    of a callable value, a type alias such as ``runner.roads.analytic.Segment``."""
    return (None, None) if what == "data" else None


def _data_docstring(app, what, name, obj, options, lines):
    """A constant's text is its doc comment or the directive's content, not the docstring
    of its type (``runner.MODELS`` is a tuple: not "Built-in immutable sequence.")."""
    inherited = prepare_docstring(type(obj).__doc__ or "")
    while inherited and not inherited[-1]:
        inherited.pop()
    if what == "data" and inherited and lines[:len(inherited)] == inherited:
        del lines[:len(inherited)]


def setup(app):
    """Connect the hooks above before numpydoc's (priority 500)."""
    app.connect("autodoc-process-signature", _data_signature, priority=400)
    app.connect("autodoc-process-docstring", _data_docstring, priority=400)
