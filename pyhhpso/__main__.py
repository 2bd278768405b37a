"""``python -m pyhhpso`` runs the ``hhpso`` command."""

from .cli.main import cli

if __name__ == "__main__":
    cli(prog_name="hhpso")
