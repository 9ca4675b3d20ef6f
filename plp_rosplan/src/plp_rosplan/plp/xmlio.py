"""Reading PLP and glue XML files safely and validating them against the shipped schemas, and
writing text into the XML files made from them so that it reads back as the same text.

Files from someone else are parsed without entity expansion, DTD loading or network access, and
only up to :data:`MAX_PLP_FILE_BYTES` (a 56 MB file took 85 s and 2.6 GB to validate).  Files
written for the original Detect schema (namespace ``http://tempuri.org/XMLSchema.xsd`` with qualified
children) are rewritten in memory to the ``PLP-schemas`` form before validation, so they load too.
"""

from __future__ import annotations

import io
import os
import re
import threading
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Protocol, cast

from lxml import etree

from plp_rosplan.plp.diagnostics import DiagnosticSink
from plp_rosplan.plp.schemas import SCHEMA_DIR

PLP_NAMESPACE = "PLP-schemas"
LEGACY_DETECT_NAMESPACE = "http://tempuri.org/XMLSchema.xsd"
GLUE_ROOT = "code_generator_glue"
# Real PLP and glue files are a few kB (the largest shipped, 8 kB); 1 MiB leaves a hundredfold room.
MAX_PLP_FILE_BYTES = 1 << 20
SCHEMA_OF_ROOT = {
    "achieve_plp": "achieve.xsd",
    "observe_plp": "observe.xsd",
    "maintain_plp": "maintain.xsd",
    "detect_plp": "detect.xsd",
    GLUE_ROOT: "glue.xsd",
}


@dataclass(frozen=True)
class Document:
    """A parsed file whose root is a PLP or glue element; ``kind`` is the root's local name."""

    path: Path
    root: etree._Element
    kind: str


class _LogEntry(Protocol):
    """What a schema validation error tells."""

    line: int
    message: str


@cache
def _schema(file_name: str) -> etree.XMLSchema:
    return etree.XMLSchema(etree.parse(str(SCHEMA_DIR / file_name)))


_parsers = threading.local()


def _parser() -> etree.XMLParser:
    """This thread's parser: made once, as making one costs a sixth of parsing a PLP file, and one
    per thread, as an lxml parser must not parse in two threads at once."""
    parser: etree.XMLParser | None = getattr(_parsers, "parser", None)
    if parser is None:
        parser = _parsers.parser = etree.XMLParser(
            resolve_entities=False,
            no_network=True,
            load_dtd=False,
            huge_tree=False,
            remove_comments=True,
            remove_pis=True,
        )
    return parser


class FileTooLarge(ValueError):
    """A file beyond :data:`MAX_PLP_FILE_BYTES`; the message says how large it is and the limit."""


def parse_file(path: Path) -> etree._ElementTree:
    """The file's XML tree; raises ``OSError``, ``etree.XMLSyntaxError`` or :class:`FileTooLarge`.

    The file is read through one descriptor and never beyond the bound, so a device or a file that
    grows is bounded too."""
    with open(path, "rb") as file:
        data = file.read(MAX_PLP_FILE_BYTES + 1)
        size = max(len(data), os.fstat(file.fileno()).st_size)
    if len(data) > MAX_PLP_FILE_BYTES:
        raise FileTooLarge(
            f"PLP file is {size / 2**20:.1f} MB; the limit is {MAX_PLP_FILE_BYTES / 2**20:g} MB (real PLP "
            "and glue files are a few kB): check that this is the right file"
        )
    return etree.parse(io.BytesIO(data), _parser(), base_url=str(path))


def local_name(element: etree._Element) -> str:
    return etree.QName(element).localname


def line_of(element: etree._Element) -> int:
    """The element's 1-based source line, 0 when unknown (an element built in code)."""
    # lxml's type stubs leave ``sourceline`` untyped; it is an int or None.
    line: object = element.sourceline
    return line if isinstance(line, int) else 0


def children(element: etree._Element | None, tag: str | None = None) -> list[etree._Element]:
    """The child elements (all, or those named ``tag``), without comments; none for no element."""
    if element is None:
        return []
    # Filtered inside lxml: no Python object is made for a child that is not wanted.
    return list(element.iterchildren(tag if tag is not None else etree.Element))


def child(element: etree._Element | None, tag: str) -> etree._Element | None:
    """The first child named ``tag``, None when there is none."""
    found = children(element, tag)
    return found[0] if found else None


class SchemaMismatch(LookupError):
    """A document that lacks what its schema requires: it was read without being validated."""


def required_child(element: etree._Element, tag: str) -> etree._Element:
    """The first child named ``tag``, which the schema requires of ``element``."""
    found = child(element, tag)
    if found is None:
        raise SchemaMismatch(
            f"line {line_of(element)}: <{element.tag}> has no <{tag}>, which the schema requires; "
            "read only schema-valid documents"
        )
    return found


def attribute(element: etree._Element, name: str) -> str:
    """The attribute ``name``, which the schema requires of ``element``."""
    value = element.get(name)
    if value is None:
        raise SchemaMismatch(
            f"line {line_of(element)}: <{element.tag}> has no {name}, which the schema requires; "
            "read only schema-valid documents"
        )
    return value


def _drop_legacy_namespace(root: etree._Element) -> None:
    for element in root.iter(f"{{{LEGACY_DETECT_NAMESPACE}}}*"):
        element.tag = local_name(element)
    root.tag = f"{{{PLP_NAMESPACE}}}{root.tag}"
    etree.cleanup_namespaces(root)


def parse_root(path: Path, sink: DiagnosticSink, tree: etree._ElementTree | None = None) -> Document | None:
    """Parses the file (unless ``tree`` is its :func:`parse_file` result, which this may change)
    and checks its root; reports problems into ``sink`` and returns None on any."""
    if tree is None:
        try:
            tree = parse_file(path)
        except FileTooLarge as error:
            sink.error(1, str(error))
            return None
        except OSError as error:
            sink.error(0, f"cannot read file: {error}")
            return None
        except etree.XMLSyntaxError as error:
            sink.error(error.lineno or 0, f"not well-formed XML: {error.msg}")
            return None
    root = tree.getroot()
    name, namespace = local_name(root), etree.QName(root).namespace
    if name not in SCHEMA_OF_ROOT:
        sink.error(
            line_of(root),
            f"root element <{name}> is not a PLP or glue file; expected one of {', '.join(SCHEMA_OF_ROOT)}",
        )
        return None
    if namespace == LEGACY_DETECT_NAMESPACE and name == "detect_plp":
        _drop_legacy_namespace(root)
    elif namespace != PLP_NAMESPACE:
        sink.error(
            line_of(root),
            f"root element <{name}> must be in namespace '{PLP_NAMESPACE}' (write "
            f'<plps:{name} xmlns:plps="{PLP_NAMESPACE}" ...>), found '
            f"{repr(namespace) if namespace else 'no namespace'}",
        )
        return None
    return Document(path, root, name)


def validate(document: Document, sink: DiagnosticSink) -> bool:
    """Checks the document against its schema; reports every violation with its line."""
    schema = _schema(SCHEMA_OF_ROOT[document.kind])
    try:
        if schema.validate(document.root):
            return True
    except etree.XMLSchemaValidateError as error:
        # libxml2 gives up on unresolved entity references (entities are never expanded here).
        sink.error(
            line_of(document.root) or 1,
            f"schema validation impossible: {error}; PLP and glue files must not use DOCTYPE entities",
        )
        return False
    # lxml's type stubs give the error log no members; it iterates over its entries.
    for entry in cast(Iterable[_LogEntry], schema.error_log):
        sink.error(entry.line, f"schema: {entry.message}")
    return False


def read_document(
    path: Path, sink: DiagnosticSink, tree: etree._ElementTree | None = None
) -> Document | None:
    """A parsed, schema-valid document, or None after reporting why not (``tree``: as in
    :func:`parse_root`)."""
    document = parse_root(path, sink, tree)
    if document is None or not validate(document, sink):
        return None
    return document


# ---------------------------------------------------------------- writing

# XML 1.0 cannot carry these characters at all, not even as character references.
_NOT_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")
# Whitespace other than a space is written as a reference: a parser turns a raw tab or line break
# in an attribute value into a space, and a raw \r\n anywhere into \n.
_REFERENCES = {
    "&": "&amp;",
    "<": "&lt;",
    ">": "&gt;",
    '"': "&quot;",
    "'": "&apos;",
    "\t": "&#9;",
    "\n": "&#10;",
    "\r": "&#13;",
}


class NotXMLText(ValueError):
    """Text that no XML 1.0 document can hold."""


def xml_escaped(text: str) -> str:
    """``text`` for an XML attribute value (either quote) or element text, read back exactly."""
    found = _NOT_XML.search(text)
    if found is not None:
        raise NotXMLText(f"{text!r} holds {found.group()!r}, which an XML file cannot hold")
    return "".join(_REFERENCES.get(c, c) for c in text)


def inert_line(text: str, unsafe: str = "") -> str:
    """``text`` as one line of printable ASCII, every other character (and those of ``unsafe``)
    replaced by ``?``: what may be shown in a comment or docstring, where no escape exists."""
    return "".join(c if " " <= c <= "~" and c not in unsafe else "?" for c in text)


def xml_comment_text(text: str, unsafe: str = "") -> str:
    """:func:`inert_line` for the inside of an XML comment, which ``--`` would end or break."""
    return re.sub(r"-(?=-|$)", "?", inert_line(text, unsafe))
