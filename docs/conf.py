# Sphinx configuration of the docs site (`make docs`; scripts/build_docs.py runs Doxygen first and
# passes the XML directory in VTOLKIT_DOXYGEN_XML). Debian packages only: python3-sphinx,
# python3-breathe, python3-myst-parser, doxygen.
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
# The pure-Python parts of the module import without the compiled extension; a build tree's
# module (VTOLKIT_PYTHON_DIR) documents the same files.
sys.path.insert(0, os.environ.get("VTOLKIT_PYTHON_DIR", str(ROOT / "python")))

project = "vtolkit"
author = "the vtolkit authors"
copyright = "vtolkit authors"
release = "0.1.0"

extensions = ["myst_parser", "breathe", "sphinx.ext.autodoc"]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "img/README*"]
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3
suppress_warnings = ["myst.header"]

breathe_projects = {"vtolkit": os.environ.get("VTOLKIT_DOXYGEN_XML", str(ROOT / "build" / "docs" / "doxygen" / "xml"))}
breathe_default_project = "vtolkit"
breathe_default_members = ("members",)

autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": True}
autodoc_mock_imports = []
add_module_names = False

html_theme = "alabaster"
html_static_path = []
html_title = "vtolkit"


class _NamespaceRedeclared:
    """Each header's page re-declares the namespaces it opens (breathe renders a file's
    innernamespace); Sphinx's C++ domain reports that as a duplicate declaration, with no warning
    type to suppress. Drop exactly those (namespace names only); any other duplicate still fails."""

    NAMESPACES = ("vtolkit", "aero", "detail")

    def filter(self, record):
        text = record.getMessage() if hasattr(record, "getMessage") else str(record.msg)
        if "Duplicate C++ declaration" not in text:
            return True
        return not any(f"Declaration is '.. cpp:type:: {ns}'." in text for ns in self.NAMESPACES)


def setup(app):
    import logging
    logging.getLogger("sphinx.sphinx.domains.cpp").addFilter(_NamespaceRedeclared())
