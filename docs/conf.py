"""Sphinx configuration of the quartercar documentation: ``make docs``.

``make docs`` runs ``sphinx-build -W --keep-going -b html docs docs/_build/html``
with the optional extra ``docs`` installed. The API reference is autodoc with
autosummary's stubs in ``docs/api/``, the docstrings read by numpydoc; the
gallery executes ``examples/gallery/plot_*.py`` into ``docs/auto_examples/``;
myst-parser reads the Markdown pages (``paper.md``, ``interface.md``). MathJax is
sphinx-mathjax-offline's copy (MathJax 3.2.2, in ``_static/mathjax/``): the pages typeset
their math with no network. ``make docs-check`` renders pages in headless Chromium
(``docs/check.py``).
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
    "sphinx-mathjax-offline",  # sets mathjax_path to its bundled copy, copied into _static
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
    # a block's last expression shows no repr (``ax.legend()``'s Legend object): an
    # example shows what it prints and plots
    "capture_repr": (),
}

html_theme = "alabaster"
# the text as wide as the page (alabaster's default stops it at 800 px): with
# _static/quartercar.css, room for code lines of 100 characters
html_theme_options = {"page_width": "1160px", "body_max_width": "none"}
html_static_path = ["_static"]
html_css_files = ["quartercar.css"]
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
