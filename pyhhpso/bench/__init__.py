"""The paper's comparison and the worlds that stress the planner: :mod:`.runner` (many
seeded plans per scenario, algorithm and mode, summarized as Table 2 and Figure 4) and
:mod:`.hard_worlds` (seeded families of worlds, each with a known feasible path)."""
