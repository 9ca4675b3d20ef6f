"""What a PLP author runs before anything moves: ``plp generate`` (``generate_command``; ``codegen``
checks every PLP and glue file and writes the dispatcher files and the launch file from
``templates/``), ``plp validate --problem`` (``problem_validate_command`` over ``problem_checks``:
a library against a problem), and ``plp scaffold`` (``scaffold_command``; ``scaffold`` drafts a PLP
and glue file for a module, ``scaffold_client`` asks the master what the module's channel is).

Generated files only configure ``plp_rosplan.plp_dispatcher``; every string they take from a PLP or
glue file goes in through an escape, never as raw text.
"""
