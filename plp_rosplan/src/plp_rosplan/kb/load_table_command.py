"""``plp load-table FILE... [--knowledge-base NAME]``: puts every message of the tables into the KB's
message store under its object name (see :mod:`plp_rosplan.plp.message_table`).  All tables are
checked before anything is stored, and before the command becomes a ROS node (so that a bad table
is reported at once, master or not); exit status 1 with one ``file:line: error: reason`` line for a
bad table, or the reason when the store cannot be reached.  ``dispatchers.launch`` runs it as a node
at launch."""

from __future__ import annotations

import argparse
import sys

from plp_rosplan.kb.kb_services import KNOWLEDGE_BASE_NODE


def run(arguments: argparse.Namespace) -> int:
    # Imported here: rospy and the message classes are only needed by this subcommand.
    from plp_rosplan.kb.table_messages import table_messages
    from plp_rosplan.plp.message_table import TableError, read_table

    try:
        tables = [(path, table_messages(read_table(path))) for path in arguments.tables]
    except TableError as error:
        sys.stderr.write(f"{error.diagnostic}\n")
        return 1
    from plp_rosplan.kb.table_loader_client import LoadError, start_loader_node, store_tables

    start_loader_node()
    try:
        lines = store_tables(tables, arguments.knowledge_base, arguments.wait)
    except (LoadError, OSError) as error:
        sys.stderr.write(f"plp load-table: {error}\n")
        return 1
    for line in lines:
        print(line)
    return 0


def add_command(subcommands: argparse._SubParsersAction) -> None:
    parser = subcommands.add_parser(
        "load-table",
        help="load YAML/JSON tables of messages into the knowledge base's message store",
        description="Store every entry of each table (object name -> message) in the message store "
        "of the knowledge base, where dispatchers find them (glue: stored(object)).",
    )
    parser.add_argument("tables", nargs="+", metavar="FILE", help="table files (YAML or JSON)")
    parser.add_argument(
        "--knowledge-base", default=KNOWLEDGE_BASE_NODE, metavar="NAME", help="(default: %(default)s)"
    )
    parser.add_argument(
        "--wait",
        type=float,
        default=10.0,
        metavar="SECONDS",
        help="how long to wait for the KB (default: %(default)s)",
    )
    parser.set_defaults(run=run)
