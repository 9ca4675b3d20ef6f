"""The XML schemas of PLP and glue files, shipped as package data beside this file."""

from pathlib import Path

SCHEMA_DIR = Path(__file__).resolve().parent
