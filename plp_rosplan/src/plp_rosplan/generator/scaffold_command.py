"""``plp scaffold (--action NAME | --service NAME | --topic NAME) --out DIR [--type pkg/Type]
[--kind achieve|observe|maintain|detect] [--name PLP_NAME]``: writes a PLP and glue skeleton for a
running module (see :mod:`plp_rosplan.generator.scaffold`).  ``--type`` skips the ROS master (the
type as the master would say it); ``--kind`` defaults to observe for a service that answers data,
else achieve; ``--name`` defaults to the channel's name."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from plp_rosplan.plp.glue import (
    MESSAGE_TYPE_RULE,
    ROS_NAME_RULE,
    ChannelKind,
    is_message_type,
    is_ros_name,
    shown,
)


def run(arguments: argparse.Namespace) -> int:
    from plp_rosplan.generator.scaffold import ScaffoldError, channel_fields, skeleton, write_skeleton
    from plp_rosplan.plp.plp_model import PLPKind
    from plp_rosplan.runs.message_types import MessageTypeError

    kind, name = next(
        (k, n)
        for k, n in (
            (ChannelKind.ACTION, arguments.action),
            (ChannelKind.SERVICE, arguments.service),
            (ChannelKind.TOPIC, arguments.topic),
        )
        if n
    )
    if not is_ros_name(name):
        sys.stderr.write(
            f"plp scaffold: --{kind.name.lower()} {shown(name)} is not a ROS name: {ROS_NAME_RULE}\n"
        )
        return 1
    type_name = arguments.type
    try:
        if not type_name:
            from plp_rosplan.generator.scaffold_client import ChannelNotFound, channel_type

            try:
                type_name = channel_type(kind, name)
            except ChannelNotFound as error:
                sys.stderr.write(f"plp scaffold: {error}\n")
                return 1
        if not is_message_type(type_name):
            sys.stderr.write(
                f"plp scaffold: type {shown(type_name)} is not a message type: {MESSAGE_TYPE_RULE}\n"
            )
            return 1
        plp_kind = PLPKind(arguments.kind) if arguments.kind else None
        made = skeleton(
            kind, name, type_name, channel_fields(kind, name, type_name), plp_kind, arguments.name
        )
        written = write_skeleton(made, Path(arguments.out))
    except (MessageTypeError, ScaffoldError, FileExistsError, OSError) as error:
        sys.stderr.write(f"plp scaffold: {error}\n")
        return 1
    article = "an" if made.kind[0] in "aeiou" else "a"
    print(f"wrote {', '.join(str(p) for p in written)} ({article} {made.kind} PLP)")
    return 0


def add_command(subcommands: argparse._SubParsersAction) -> None:
    from plp_rosplan.plp.plp_model import PLPKind

    parser = subcommands.add_parser("scaffold", help="write a PLP and glue skeleton for a running module")
    which = parser.add_mutually_exclusive_group(required=True)
    which.add_argument("--action", metavar="NAME", help="an actionlib server, e.g. /go_to_point")
    which.add_argument("--service", metavar="NAME", help="a service the module serves, e.g. /where_is")
    which.add_argument("--topic", metavar="NAME", help="a topic the module listens to")
    parser.add_argument("--out", required=True, metavar="DIR", help="folder for NAME.xml and NAME_glue.xml")
    parser.add_argument("--type", metavar="pkg/Type", help="the channel's type (default: ask the ROS master)")
    parser.add_argument(
        "--kind",
        choices=[k.value for k in PLPKind],
        help="the PLP kind to draft (default: observe for a service that answers data, i.e. whose "
        "response has fields beyond a bool success and a string message; achieve otherwise)",
    )
    parser.add_argument(
        "--name",
        metavar="PLP_NAME",
        help="the PLP's name (default: from the channel, /arm/grasp -> arm_grasp)",
    )
    parser.set_defaults(run=run)
