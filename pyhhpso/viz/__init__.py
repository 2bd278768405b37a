"""What hhpso shows people: :mod:`.plots` (every figure: scenarios, plans, trajectories,
flights), :mod:`.view3d` (the interactive 3D view, ``pyhhpso.viz.view(...)``),
:mod:`.report` and :mod:`.explain` (the text reports of an evaluation and why a plan
fails), :mod:`.progress` (the progress bar of long commands)."""


def __getattr__(name: str):
    # pyhhpso.viz.view: the 3D view's figure, its module imported only when asked for.
    if name == "view":
        from .view3d import view

        return view
    raise AttributeError(f"module 'pyhhpso.viz' has no attribute {name!r}")
