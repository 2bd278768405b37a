"""The ``hhpso`` command line (installed as the subpackage ``pyhhpso.cli``)."""
