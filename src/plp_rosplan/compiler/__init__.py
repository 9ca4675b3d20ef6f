"""PLP -> PDDL: a library of PLPs as a planning domain, a problem template and (PO mode) assumptions.

Public API:

* ``compilation.compile_library(library, options) -> Compilation`` (domain, template, schemas,
  report); ``compilation.write_outputs(compilation, out_dir, problem=None, assume={})``;
* ``options.CompileOptions(mode=Mode.NFO|PO, temporal=True, numeric=True, domain_name=...)``;
* ``mapping.action_mapping(plp, library, options) -> ActionMapping`` and
  ``mapping.mappings(compilation)``: what was compiled per PLP, for dispatchers;
* ``assumptions.read_assumptions(path) -> AssumptionSet`` (and ``write_assumptions``);
* ``po_problem.po_problem(domain, schemas, problem, assume)``: a user problem at knowledge level;
* ``check.check_written(domain, problems, classical)``: re-reading with independent readers;
* ``command``: the ``plp compile`` subcommand.

The rules live with the code that applies them: ``naming`` (PDDL names, made-up predicates),
``formulas``/``effects``/``numeric`` (translation tables), ``actions`` (semantics per PLP kind),
``estimates`` (durations and costs), ``emit`` (durative/classical form, requirements, template),
``knowledge`` (PO knowledge translation), ``po_problem`` (assumption policy), ``assumptions`` (file
format), ``vocabulary`` and ``scope`` (library-wide facts, PLP names as PDDL terms).
"""
