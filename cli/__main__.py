"""``python -m pyhhpso.cli`` runs the ``hhpso`` command."""

from .main import cli

if __name__ == "__main__":
    cli(prog_name="hhpso")
