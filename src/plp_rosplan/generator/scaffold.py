"""``plp scaffold``: a PLP and glue skeleton for a module's action server, service or topic.

Given the channel's kind, name and ROS type, every field of the goal/request/message becomes an
execution parameter sent to the module, every field of the result/response an output parameter and
every feedback field an input parameter, each with its ``parameter_location``.  What only the user
can say is written between ``<!-- CHOICE: what to decide -->`` and ``<!-- END CHOICE -->``: the
preconditions, the goal, the probabilities and runtimes, and the execution parameters themselves
(replace numeric goal fields by a PDDL object and glue ``field_value``s from data, see
:mod:`plp_rosplan.plp.value_sources`).  Everything here is pure: the field lists come from the genpy
classes (:func:`channel_fields`), the ROS master is only asked for the type (``scaffold_client``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from plp_rosplan.plp.glue import TYPE_ATTRIBUTE, Channel, ChannelKind, Glue, MessagePart
from plp_rosplan.plp.xmlio import xml_comment_text, xml_escaped
from plp_rosplan.runs.transports import channel_types

CHOICE_BEGIN = "<!-- CHOICE:"
CHOICE_END = "<!-- END CHOICE -->"
_SENT = {
    ChannelKind.TOPIC: MessagePart.MESSAGE,
    ChannelKind.SERVICE: MessagePart.REQUEST,
    ChannelKind.ACTION: MessagePart.GOAL,
}


_FREQUENCY = ' read_frequency="1"'


@dataclass(frozen=True)
class Skeleton:
    plp_name: str
    plp_text: str
    glue_text: str


def channel_fields(kind: ChannelKind, name: str, type_name: str) -> dict[MessagePart, list[str]]:
    """The top-level fields of each part of the channel's messages (imports the genpy classes)."""
    channel = Channel(kind, name, type_name)
    types = channel_types(Glue(), channel)
    return {part: list(getattr(cls, "__slots__", ())) for part, cls in types.parts.items()}


def plp_name_of(channel_name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]+", "_", channel_name.strip("/")).strip("_").lower() or "module"


def skeleton(kind: ChannelKind, name: str, type_name: str, fields: dict[MessagePart, list[str]]) -> Skeleton:
    """The PLP and glue texts; the channel's name and type are written as XML attribute values and,
    in the comment that says where the skeleton comes from, as an inert one-line rendition."""
    plp = plp_name_of(name)
    origin = xml_comment_text(f"{kind.value} {name} ({type_name})")
    sent = fields.get(_SENT[kind], [])
    answered = fields.get(MessagePart.RESULT, fields.get(MessagePart.RESPONSE, []))
    feedback = fields.get(MessagePart.FEEDBACK, [])
    channel_open = (
        f'<{kind.value} name="{xml_escaped(name)}" {TYPE_ATTRIBUTE[kind]}="{xml_escaped(type_name)}">'
    )
    part_attribute = (lambda p: "") if kind is ChannelKind.TOPIC else (lambda p: f' part="{p.value}"')

    def location(parameter: str, part: MessagePart) -> str:
        return (
            f'  <parameter_location>\n    <param name="{xml_escaped(parameter)}" />\n    {channel_open}\n'
            f'      <field_in_message field_name="{xml_escaped(parameter)}"{part_attribute(part)} />\n'
            f"    </{kind.value}>\n  </parameter_location>\n"
        )

    def params(names: list[str], extra: str = "") -> str:
        return "".join(f'      <param name="{xml_escaped(n)}"{extra} />\n' for n in names)

    answered_part = MessagePart.RESULT if kind is ChannelKind.ACTION else MessagePart.RESPONSE
    glue = (
        '<?xml version="1.0" encoding="utf-8"?>\n'
        f"<!-- Written by plp scaffold from {origin}. -->\n"
        '<plps:code_generator_glue xmlns:plps="PLP-schemas">\n'
        f"  {CHOICE_BEGIN} how the module gets its goal: as written, each field is an execution parameter\n"
        "       the planner passes; for places, give the PLP a PDDL object parameter instead, mark it\n"
        "       here and fill the fields from data in the trigger (stored(place).x, x_of(place),\n"
        "       ros_param('/places', place, 'x')), with a <message_table file=\"places.yaml\"/> -->\n"
        + "".join(location(f, _SENT[kind]) for f in sent)
        + f"  {CHOICE_END}\n"
        + "".join(location(f, answered_part) for f in answered if kind is not ChannelKind.TOPIC)
        + "".join(location(f, MessagePart.FEEDBACK) for f in feedback)
        + f"  <trigger>\n    {channel_open}\n"
        f"      {CHOICE_BEGIN} goal fields from data or constants (field_value) -->\n      {CHOICE_END}\n"
        f"    </{kind.value}>\n  </trigger>\n"
        + (
            f"  <stop>\n    {channel_open.replace('>', ' />')}\n  </stop>\n"
            if kind is ChannelKind.ACTION
            else ""
        )
        + "</plps:code_generator_glue>\n"
    )
    outputs = answered if kind is not ChannelKind.TOPIC else []
    plp_text = (
        '<?xml version="1.0" encoding="utf-8"?>\n'
        f"<!-- Written by plp scaffold from {origin}. -->\n"
        f'<plps:achieve_plp name="{plp}" version="1.0" glue_file_location="{plp}_glue.xml"\n'
        '                  xmlns:plps="PLP-schemas">\n  <parameters>\n    <execution_parameters>\n'
        f'      {CHOICE_BEGIN} what the planner passes (a PDDL object: type="waypoint") -->\n'
        + params(sent)
        + f"      {CHOICE_END}\n    </execution_parameters>\n"
        + (
            f"    <input_parameters>\n{params(feedback, _FREQUENCY)}    </input_parameters>\n"
            if feedback
            else ""
        )
        + (f"    <output_parameters>\n{params(outputs)}    </output_parameters>\n" if outputs else "")
        + "  </parameters>\n"
        f"  {CHOICE_BEGIN} preconditions, side effects and the goal, as PDDL predicates -->\n"
        "  <achievement_goal>\n"
        f'    <predicate_condition name="{plp}_done" />\n'
        "  </achievement_goal>\n"
        f"  {CHOICE_END}\n"
        f"  {CHOICE_BEGIN} how often it succeeds and how long it takes (plp calibrate measures them) -->\n"
        '  <success_probability>\n    <probability value="0.9" />\n  </success_probability>\n'
        "  <runtime_given_success>\n    <distribution>\n      <uniform>\n"
        '        <lower_bound value="1" />\n        <upper_bound value="10" />\n'
        "      </uniform>\n    </distribution>\n  </runtime_given_success>\n"
        f"  {CHOICE_END}\n"
        "</plps:achieve_plp>\n"
    )
    return Skeleton(plp, plp_text, glue)


def without_choices(text: str) -> str:
    """``text`` with every marked choice taken out (what scaffold's output and an edited copy of it
    must still share)."""
    return re.sub(re.escape(CHOICE_BEGIN) + r".*?" + re.escape(CHOICE_END), "", text, flags=re.S)


def write_skeleton(made: Skeleton, out_dir: Path) -> list[Path]:
    """Writes ``<name>.xml`` and ``<name>_glue.xml``; refuses to overwrite (the user's edits)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / f"{made.plp_name}.xml", out_dir / f"{made.plp_name}_glue.xml"]
    existing = [str(p) for p in paths if p.exists()]
    if existing:
        raise FileExistsError(f"{', '.join(existing)} exist; scaffold never overwrites (remove them first)")
    for path, text in zip(paths, (made.plp_text, made.glue_text)):
        path.write_text(text, encoding="utf-8")
    return paths
