"""The PLP language: typed model, schemas, loading with clear errors, expressions and glue.

Modules: ``plp_model`` (the four PLP kinds), ``kinds`` (what each kind means, one profile per kind),
``conditions`` (condition and effect AST), ``expression_tree`` (the expressions' nodes, printer and
names), ``expressions`` (their grammar), ``grammar_cache`` (the grammar's parse tables kept for the
next process, safely), ``evaluation`` (the safe interpreter), ``glue`` (glue files),
``value_sources`` (values from data in glue expressions), ``message_table`` (tables of messages by
object name), ``robot_scope`` (one library for several robots), ``library_loader`` (files and
libraries), ``checks`` (semantic rules), ``diagnostics`` (problems), ``validate_command`` (the
``plp validate`` command), ``xmlio`` and ``model_builder`` (XML to model), ``schemas`` (the XML
schemas).
"""
