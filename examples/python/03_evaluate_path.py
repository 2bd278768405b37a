"""Evaluate a hand-made path under the paper's model and see why it fails.

    python examples/python/03_evaluate_path.py
"""
import numpy as np

import pyhhpso

scenario = pyhhpso.load_scenario("3")
straight = np.linspace(scenario.start, scenario.goal, 35)  # (35, 3) waypoints
ev = pyhhpso.evaluate(scenario, straight)
print("straight line: success", ev.success, "| strict", ev.strict_success)
for key, value in ev.to_dict().items():
    print(f"  {key:24s} {value}")

# The fast path for your own optimizer: many decision vectors at once, GIL released.
problem = pyhhpso.Problem(scenario)
rng = np.random.default_rng(0)
X = rng.uniform(problem.lower, problem.upper, size=(10_000, problem.dimension))
fitness = problem.fitness_batch(X, pyhhpso.FINAL_PENALTY)
print(f"best of 10,000 random control polygons: fitness {fitness.min():.3f}")
