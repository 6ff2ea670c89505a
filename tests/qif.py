"""Validation of QIF exports against the official QIF 3.0 schema set, for every test that makes one.

The schema set lives beside the repository (`../shared/qif3`, or FRAME_QIF_SCHEMA_DIR); it is
compiled once per process, since every export of the suite goes through the same check.
"""

from __future__ import annotations

import os
from functools import cache
from pathlib import Path

from lxml import etree

QIF_NS = {"q": "http://qifstandards.org/xsd/qif3"}


# Where the schema set is looked for, after FRAME_QIF_SCHEMA_DIR: `shared/qif3` beside the
# repository or beside any folder above it (a CI clone may sit deeper than the checkout), then
# this workplace's shared folder.
WORKPLACE_SCHEMA_DIR = Path("/work/shared/qif3")


def schema_dir() -> Path:
    """The folder holding QIFApplications/ and QIFLibrary/ of QIF 3.0."""
    override = os.environ.get("FRAME_QIF_SCHEMA_DIR")
    if override:
        return Path(override)
    repo = Path(__file__).resolve().parents[1]
    candidates = [folder / "shared" / "qif3" for folder in repo.parents]
    candidates.append(WORKPLACE_SCHEMA_DIR)
    found = [c for c in candidates if (c / "QIFApplications" / "QIFDocument.xsd").is_file()]
    return found[0] if found else candidates[0]


@cache
def qif_schema(folder: Path | None = None) -> etree.XMLSchema:
    """The compiled QIF 3.0 schema (top level QIFApplications/QIFDocument.xsd)."""
    top = (folder or schema_dir()) / "QIFApplications" / "QIFDocument.xsd"
    if not top.is_file():
        raise FileNotFoundError(f"QIF 3.0 schema not found at {top}; set FRAME_QIF_SCHEMA_DIR")
    return etree.XMLSchema(etree.parse(str(top)))


def assert_valid_qif(xml: bytes) -> etree._ElementTree:
    """Parse `xml` and fail with every schema error unless it is a valid QIF 3.0 document."""
    assert xml.startswith(b"<?xml"), "a QIF document starts with an XML declaration"
    tree = etree.ElementTree(etree.fromstring(xml, etree.XMLParser(resolve_entities=False)))
    schema = qif_schema()
    if not schema.validate(tree):
        errors = "\n".join(f"line {e.line}: {e.message}" for e in schema.error_log)
        raise AssertionError(f"not a valid QIF 3.0 document:\n{errors}")
    return tree
