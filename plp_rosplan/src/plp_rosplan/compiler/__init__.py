"""PLP -> PDDL: a library of PLPs as a planning domain, a problem template and (PO mode) assumptions.

Public API:

* ``compilation.compile_library(library, options) -> Compilation`` (domain, template, schemas,
  report); ``compilation.write_outputs(compilation, out_dir, problem=None, assume={})``;
* ``options.CompileOptions(mode=Mode.NFO|PO, temporal=True, numeric=True, domain_name=...)``;
* ``mapping.action_mapping(plp, library, options) -> ActionMapping`` and
  ``mapping.mappings(compilation)``: what was compiled per PLP, for dispatchers;
* ``assumption_file.read_assumptions(path) -> AssumptionSet`` (and ``assumption_file.write_assumptions``);
* ``po_problem.po_problem(domain, schemas, problem, assume)``: a user problem at knowledge level;
* ``check.check_written(domain, problems, classical)``: re-reading with independent readers;
* ``compile_command``: the ``plp compile`` subcommand.

Layer 2: imports only ``plp``, ``pddl`` and itself.  The rules live with the code that applies
them: ``naming`` (PDDL names, made-up predicates), ``formulas``/``effect_translation``/``numeric``
(translation tables), ``actions`` (what each PLP kind's profile, :mod:`plp_rosplan.plp.kinds`, makes
of an action), ``estimates`` (durations and costs), ``emit`` (durative/classical form,
requirements, template), ``knowledge`` (PO knowledge translation), ``po_problem`` (assumption
policy), ``assumption_file`` (file format), ``findings`` (the report), ``vocabulary`` and ``scope``
(library-wide facts, PLP names as PDDL terms).
"""
