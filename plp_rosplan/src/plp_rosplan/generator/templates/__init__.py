"""The jinja2 templates of ``plp generate``."""

from pathlib import Path

TEMPLATE_DIR = Path(__file__).resolve().parent
