"""Plan the paper's scenario 4 with HHPSO and its two ablations, print what each found.

    python examples/python/01_plan_scenario.py [OUT.png]
"""
import sys

import pyhhpso
from pyhhpso.viz import plots

scenario = pyhhpso.load_scenario("scenario4")
for algorithm in ("hhpso", "heuristic-pso", "hybrid-pso"):
    result = pyhhpso.plan(scenario, algorithm=algorithm, seed=1)
    print(f"{algorithm:14s} success={result.success!s:5s} strict={result.strict_success!s:5s} "
          f"fitness={result.fitness:.3f} CV={result.constraint_value:.4f} "
          f"evaluations={result.evaluations} time={result.time_s * 1e3:.1f} ms")

best = pyhhpso.plan(scenario, seed=1)
out = sys.argv[1] if len(sys.argv) > 1 else "plan_scenario4.png"
plots.save_plan_plot(scenario, best.waypoints, out, title="HHPSO on scenario 4")
print("wrote", out)
