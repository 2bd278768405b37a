"""What hhpso shows people: :mod:`.plots` (every figure: scenarios, plans, trajectories,
flights), :mod:`.report` and :mod:`.explain` (the text reports of an evaluation and why a
plan fails), :mod:`.progress` (the progress bar of long commands)."""
