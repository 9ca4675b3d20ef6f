"""``plp scaffold``: a PLP and glue skeleton for a module's action server, service or topic.

Given the channel's kind, name and ROS type, every field of the goal/request/message becomes an
execution parameter sent to the module, every field of the result/response an output parameter and
every feedback field an input parameter, each with its ``parameter_location``.  What only the user
can say is written between ``<!-- CHOICE: what to decide -->`` and ``<!-- END CHOICE -->``: the
preconditions, the goal, the probabilities and runtimes, and the execution parameters themselves
(replace numeric goal fields by a PDDL object and glue ``field_value``s from data, see
:mod:`plp_rosplan.plp.value_sources`).  Everything here is pure: the field lists come from the genpy
classes (:func:`channel_fields`), the ROS master is only asked for the type (``scaffold_client``).

The kind (:func:`default_kind`, or the user's): a service whose response holds data, not only
std_srvs/Trigger's ``success`` and ``message``, is an observe PLP of its first data field, indexed by
the request fields (one value per request) and observed only while not known (``value = NULL``, the
compiler's ``(not (kv_value ...))``); anything else is an achieve PLP, whose run a topic command
ends with the glue's ``done_when_sent`` (a topic answers nothing, so no run could succeed
otherwise).  detect needs a bool in the answer, observe any answer; maintain drafts a condition held
for a time.  Every draft validates without a warning and compiles as written.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from plp_rosplan.plp.glue import TYPE_ATTRIBUTE, Channel, ChannelKind, Glue, MessagePart, shown
from plp_rosplan.plp.plp_model import PLPKind
from plp_rosplan.plp.xmlio import xml_comment_text, xml_escaped
from plp_rosplan.runs.transports import channel_types

CHOICE_BEGIN = "<!-- CHOICE:"
CHOICE_END = "<!-- END CHOICE -->"
_SENT = {
    ChannelKind.TOPIC: MessagePart.MESSAGE,
    ChannelKind.SERVICE: MessagePart.REQUEST,
    ChannelKind.ACTION: MessagePart.GOAL,
}
_ANSWERED = {ChannelKind.SERVICE: MessagePart.RESPONSE, ChannelKind.ACTION: MessagePart.RESULT}
# A reply of only these (std_srvs/Trigger's) says whether the module did it, not what it found.
_STATUS_FIELDS = (("success", "bool"), ("message", "string"))
_FREQUENCY = ' read_frequency="1"'
_PLP_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
SETTLE_TIME = 1.0  # what a drafted done_when_sent waits, until the user measures the module

Fields = dict[MessagePart, list[tuple[str, str]]]
"""The top-level fields of each part of a channel's messages: (name, ROS type)."""


class ScaffoldError(ValueError):
    """A kind the channel cannot have (the message says why and what to do)."""


@dataclass(frozen=True)
class Skeleton:
    plp_name: str
    plp_text: str
    glue_text: str
    kind: str = PLPKind.ACHIEVE.value


def channel_fields(kind: ChannelKind, name: str, type_name: str) -> Fields:
    """The top-level fields of each part of the channel's messages (imports the genpy classes)."""
    channel = Channel(kind, name, type_name)
    types = channel_types(Glue(), channel)
    return {
        part: list(zip(getattr(cls, "__slots__", ()), getattr(cls, "_slot_types", ())))
        for part, cls in types.parts.items()
    }


def plp_name_of(channel_name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]+", "_", channel_name.strip("/")).strip("_").lower() or "module"


def _answered(kind: ChannelKind, fields: Fields) -> list[tuple[str, str]]:
    return fields.get(_ANSWERED[kind], []) if kind in _ANSWERED else []


def _data_fields(answered: list[tuple[str, str]]) -> list[tuple[str, str]]:
    return [f for f in answered if f not in _STATUS_FIELDS]


def default_kind(kind: ChannelKind, fields: Fields) -> PLPKind:
    """observe for a service that answers data (fields beyond a bool success and a string
    message), else achieve: an action or a topic command changes the world."""
    if kind is ChannelKind.SERVICE and _data_fields(_answered(kind, fields)):
        return PLPKind.OBSERVE
    return PLPKind.ACHIEVE


def skeleton(
    kind: ChannelKind,
    name: str,
    type_name: str,
    fields: Fields,
    plp_kind: PLPKind | None = None,
    plp_name: str | None = None,
) -> Skeleton:
    """The PLP and glue texts; the channel's name and type are written as XML attribute values and,
    in the comment that says where the skeleton comes from, as an inert one-line rendition.
    Raises :class:`ScaffoldError` for a kind the channel cannot serve."""
    if plp_name is not None and _PLP_NAME.fullmatch(plp_name) is None:
        raise ScaffoldError(
            f'--name {shown(plp_name)} is not a PLP name: letters, digits and "_", starting with a '
            "letter (it names the PDDL action and the files NAME.xml and NAME_glue.xml)"
        )
    plp_kind = plp_kind or default_kind(kind, fields)
    plp = plp_name or plp_name_of(name)
    origin = xml_comment_text(f"{kind.value} {name} ({type_name})")
    sent = [n for n, _ in fields.get(_SENT[kind], [])]
    answered = _answered(kind, fields)
    feedback = [n for n, _ in fields.get(MessagePart.FEEDBACK, [])]
    draft = _Draft(plp, plp_kind, kind, name, answered)
    channel_open = (
        f'<{kind.value} name="{xml_escaped(name)}" {TYPE_ATTRIBUTE[kind]}="{xml_escaped(type_name)}">'
    )
    part_attribute = (lambda p: "") if kind is ChannelKind.TOPIC else (lambda p: f' part="{p.value}"')

    def location(parameter: str, part: MessagePart, indexed: bool = False) -> str:
        index = draft.index_fields(sent, "      ") if indexed else ""
        param = (
            f'    <param name="{xml_escaped(parameter)}">\n{index}    </param>\n'
            if index
            else f'    <param name="{xml_escaped(parameter)}" />\n'
        )
        return (
            f"  <parameter_location>\n{param}    {channel_open}\n"
            f'      <field_in_message field_name="{xml_escaped(parameter)}"{part_attribute(part)} />\n'
            f"    </{kind.value}>\n  </parameter_location>\n"
        )

    def params(names: list[str], extra: str = "") -> str:
        return "".join(f'      <param name="{xml_escaped(n)}"{extra} />\n' for n in names)

    outputs = [n for n, _ in answered]
    done_when_sent = (
        f"  {CHOICE_BEGIN} the topic answers nothing: the command is done once published and the module\n"
        "       had settle_time seconds to act on it (measure it; a failure condition on a value the\n"
        "       module publishes, or a success_termination_condition, decides instead) -->\n"
        f'  <done_when_sent settle_time="{SETTLE_TIME:g}" />\n'
        f"  {CHOICE_END}\n"
        if kind is ChannelKind.TOPIC and plp_kind is PLPKind.ACHIEVE
        else ""
    )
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
        + "".join(location(f, _ANSWERED[kind], f == draft.observed) for f in outputs)
        + "".join(location(f, MessagePart.FEEDBACK) for f in feedback)
        + f"  <trigger>\n    {channel_open}\n"
        f"      {CHOICE_BEGIN} goal fields from data or constants (field_value) -->\n      {CHOICE_END}\n"
        f"    </{kind.value}>\n  </trigger>\n"
        + (
            f"  <stop>\n    {channel_open.replace('>', ' />')}\n  </stop>\n"
            if kind is ChannelKind.ACTION
            else ""
        )
        + done_when_sent
        + "</plps:code_generator_glue>\n"
    )
    output_params = "".join(
        f'      <param name="{xml_escaped(n)}">\n{draft.index_fields(sent, "        ")}      </param>\n'
        if n == draft.observed and sent
        else f'      <param name="{xml_escaped(n)}" />\n'
        for n in outputs
    )
    root = f"{plp_kind.value}_plp"
    plp_text = (
        '<?xml version="1.0" encoding="utf-8"?>\n'
        f"<!-- Written by plp scaffold from {origin}. -->\n"
        f'<plps:{root} name="{plp}" version="1.0" glue_file_location="{plp}_glue.xml"\n'
        '                  xmlns:plps="PLP-schemas">\n  <parameters>\n    <execution_parameters>\n'
        f'      {CHOICE_BEGIN} what the planner passes (a PDDL object: type="waypoint") -->\n'
        + params(sent)
        + f"      {CHOICE_END}\n    </execution_parameters>\n"
        + (
            f"    <input_parameters>\n{params(feedback, _FREQUENCY)}    </input_parameters>\n"
            if feedback
            else ""
        )
        + (f"    <output_parameters>\n{output_params}    </output_parameters>\n" if outputs else "")
        + "  </parameters>\n"
        + draft.body(sent)
        + f"</plps:{root}>\n"
    )
    return Skeleton(plp, plp_text, glue, plp_kind.value)


_RUNTIME = (
    "  <runtime_given_success>\n    <distribution>\n      <uniform>\n"
    '        <lower_bound value="1" />\n        <upper_bound value="10" />\n'
    "      </uniform>\n    </distribution>\n  </runtime_given_success>\n"
)
_ESTIMATES = (
    f"  {CHOICE_BEGIN} how often it succeeds and how long it takes (plp calibrate measures them) -->\n"
)


@dataclass(frozen=True)
class _Draft:
    """The kind-specific sections of the drafted PLP."""

    plp: str
    kind: PLPKind
    channel_kind: ChannelKind
    channel: str
    answered: list[tuple[str, str]]

    def __post_init__(self) -> None:
        what = {PLPKind.OBSERVE: "the value it observes", PLPKind.DETECT: "whether it detected"}
        if self.kind in what and not self.answered:
            answers = (
                "a topic has no reply"
                if self.channel_kind is ChannelKind.TOPIC
                else f"its {_ANSWERED[self.channel_kind].value} has no fields"
            )
            raise ScaffoldError(
                f"--kind {self.kind.value} needs a module that answers with {what[self.kind]}, but "
                f"{self.channel_kind.value} {self.channel} answers nothing ({answers}); scaffold the "
                "service or action that answers, or use --kind achieve"
            )
        if self.kind is PLPKind.DETECT and self.detection_result is None:
            raise ScaffoldError(
                f"--kind detect needs a bool field in the answer of {self.channel} to say whether it "
                f"detected; its fields: {', '.join(n for n, _ in self.answered)}; use --kind observe"
            )

    @property
    def observed(self) -> str | None:
        """The answered field an observe PLP observes: the first beyond success and message."""
        if self.kind is not PLPKind.OBSERVE:
            return None
        data = _data_fields(self.answered) or self.answered
        return data[0][0]

    @property
    def detection_result(self) -> str | None:
        return next((n for n, t in self.answered if t == "bool"), None)

    @property
    def succeeded_field(self) -> str | None:
        """A bool ``success`` the module answers with: false ends the run as failed."""
        return "success" if ("success", "bool") in self.answered else None

    @staticmethod
    def index_fields(sent: list[str], indent: str) -> str:
        return "".join(f'{indent}<field value="{xml_escaped(n)}" />\n' for n in sent)

    def _failed_when_unsuccessful(self) -> str:
        if self.succeeded_field is None or self.kind is PLPKind.DETECT:
            return ""
        return (
            "  <failure_termination_condition>\n"
            '    <formula_condition key_description="module_reports_failure">\n'
            f'      <expression value="{self.succeeded_field}" />\n      <operator type="=" />\n'
            '      <expression value="FALSE" />\n    </formula_condition>\n'
            "  </failure_termination_condition>\n"
        )

    def body(self, sent: list[str]) -> str:
        return {
            PLPKind.ACHIEVE: self._achieve,
            PLPKind.OBSERVE: self._observe,
            PLPKind.DETECT: self._detect,
            PLPKind.MAINTAIN: self._maintain,
        }[self.kind](sent)

    def _achieve(self, sent: list[str]) -> str:
        return (
            f"  {CHOICE_BEGIN} preconditions, side effects and the goal, as PDDL predicates -->\n"
            "  <achievement_goal>\n"
            f'    <predicate_condition name="{self.plp}_done" />\n'
            "  </achievement_goal>\n"
            f"  {CHOICE_END}\n"
            + _ESTIMATES
            + '  <success_probability>\n    <probability value="0.9" />\n  </success_probability>\n'
            + _RUNTIME
            + f"  {CHOICE_END}\n"
            + self._failed_when_unsuccessful()
        )

    def _observe(self, sent: list[str]) -> str:
        observed = xml_escaped(self.observed or "")
        indexed = f"{observed}({', '.join(sent)})" if sent else observed
        index = self.index_fields(sent, "      ")
        param = (
            f'    <param name="{observed}">\n{index}    </param>\n'
            if sent
            else f'    <param name="{observed}" />\n'
        )
        return (
            f"  {CHOICE_BEGIN} when to observe: as written, when the value is not known yet (the\n"
            f"       compiler makes {indexed} = NULL the precondition (not (kv_{observed} ...))); the\n"
            "       value is kept per execution parameter, as its fields say -->\n"
            "  <preconditions>\n"
            f'    <formula_condition key_description="{observed}_not_known">\n'
            f'      <expression value="{indexed}" />\n      <operator type="=" />\n'
            '      <expression value="NULL" />\n    </formula_condition>\n'
            "  </preconditions>\n"
            f"  {CHOICE_END}\n"
            f"  <observation_goal_parameter>\n{param}  </observation_goal_parameter>\n"
            + f"  {CHOICE_BEGIN} how often it fails to observe (plp calibrate measures it) -->\n"
            + '  <failure_to_observe_probability>\n    <probability value="0.1" />\n'
            "  </failure_to_observe_probability>\n"
            + f"  {CHOICE_END}\n"
            + self._failed_when_unsuccessful()
            + f"  {CHOICE_BEGIN} how long it takes (plp calibrate measures it) -->\n"
            + _RUNTIME
            + f"  {CHOICE_END}\n"
        )

    def _detect(self, sent: list[str]) -> str:
        return (
            f"  {CHOICE_BEGIN} what is detected, as a PDDL predicate of the execution parameters -->\n"
            f'  <detection_goal result_parameter_name="{self.detection_result}">\n'
            f'    <predicate_condition name="{self.plp}_detected" />\n'
            "  </detection_goal>\n"
            f"  {CHOICE_END}\n"
            f"  {CHOICE_BEGIN} how often it detects what is there (plp calibrate measures it) -->\n"
            '  <success_prob_given_condition>\n    <probability value="0.9" />\n'
            "  </success_prob_given_condition>\n"
            f"  {CHOICE_END}\n"
        )

    def _maintain(self, sent: list[str]) -> str:
        return (
            f"  {CHOICE_BEGIN} the condition the module keeps true while it runs, and when it is done -->\n"
            "  <maintained_condition>\n"
            f'    <predicate_condition name="{self.plp}_maintained" />\n'
            "    <initially_false />\n"
            "  </maintained_condition>\n"
            "  <success_termination_condition>\n"
            '    <time_exception value="10" />\n'
            "  </success_termination_condition>\n"
            f"  {CHOICE_END}\n"
            + _ESTIMATES
            + '  <success_probability>\n    <probability value="0.9" />\n  </success_probability>\n'
            + _RUNTIME
            + f"  {CHOICE_END}\n"
        )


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
