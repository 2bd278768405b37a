"""The ``hhpso`` command line: one module per command, registered in :mod:`.main`; only
wiring (options, messages, exit statuses) over the library."""
