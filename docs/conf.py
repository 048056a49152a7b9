"""Sphinx configuration of the course website; ``python -m ekfteach site --out DIR`` uses it.

The site command assembles a temporary source tree that mirrors the repository (``index.md``,
``figures.md``, ``api.md`` from this folder at its root, beside ``README.md``, ``notebooks/`` and
``docs/errata.md``), so the relative links in the notebooks and the README resolve as they do on
GitHub and in JupyterLab. Paths below are relative to this folder (Sphinx's configuration directory).
"""
project = "ekfteach"
author = "the ekfteach authors"
copyright = "the ekfteach authors"
html_title = "ekfteach: EKF localization, step by step"

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    # MathJax 3 from a package, copied into _static/mathjax: Sphinx's default mathjax_path is a CDN
    "sphinx-mathjax-offline",
]

root_doc = "index"
exclude_patterns = ["README.md", "_build"]  # README.md is only included by index.md

# the site shows the stored outputs that nbval checks; nothing is re-executed
nb_execution_mode = "off"
nb_ipywidgets_js = {}  # no widget JavaScript from a CDN: notebook 09 shows its static figure
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3

napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_ivar = True  # "Attributes" as a field list: autodoc documents the properties themselves
autodoc_member_order = "bysource"
autodoc_typehints = "none"
add_module_names = False

html_theme = "sphinx_book_theme"
html_static_path = ["_static"]
html_favicon = "_static/favicon.svg"
html_css_files = ["site.css"]
toc_object_entries_show_parents = "hide"
html_last_updated_fmt = None
html_context = {"default_mode": "light"}  # without it pydata-sphinx-theme logs a console error
html_theme_options = {
    "home_page_in_toc": True,
    "show_navbar_depth": 1,
    "use_download_button": True,
    "use_fullscreen_button": False,
    "use_repository_button": False,
    "navigation_with_keys": False,
    "extra_footer": "Math typeset by MathJax 3.2.2 (Apache License 2.0), served from this site with the "
                    "sphinx-mathjax-offline package; no page loads anything from another server.",
}
