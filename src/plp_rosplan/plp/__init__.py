"""The PLP language: typed model, schemas, loading with clear errors, expressions and glue.

Modules: ``model`` (the four PLP kinds), ``conditions`` (condition and effect AST), ``expressions``
(grammar, AST, printer), ``evaluation`` (the safe interpreter), ``glue`` (glue files), ``loader``
(files and libraries), ``checks`` (semantic rules), ``diagnostics`` (problems), ``validate`` (the
``plp validate`` command), ``reader`` and ``xmlio`` (XML to model).
"""
