"""Build a scenario of your own from JSON, check it, plan on it, and save it.

    python examples/python/02_custom_scenario.py
"""
import json

import pyhhpso

doc = {
    "name": "two-towers",
    "map": {"x_min": 0, "x_max": 60, "y_min": 0, "y_max": 40, "z_max": 60},
    "start": [5, 20, 15],
    "goal": [55, 20, 15],
    "terrain": {"type": "perlin", "seed": 3, "layers": [{"frequency": 0.03, "amplitude": 6}]},
    "radars": [{"position": [30, 10], "range": 10}],
    "missiles": [{"position": [30, 32], "range": 8}],
    "no_fly_zones": [
        {"shape": "box", "center": [30, 20], "size": [6, 4], "yaw_deg": 30},
        {"shape": "cylinder", "center": [42, 26], "radius": 3},
    ],
}
scenario = pyhhpso.Scenario.from_json(json.dumps(doc))  # ValueError names any bad field

result = pyhhpso.plan(scenario, seed=0)
print("strict success:", result.strict_success, " fitness:", round(result.fitness, 3))

# A bad document fails loudly, naming the field:
doc["radars"][0]["range"] = -2
try:
    pyhhpso.Scenario.from_json(json.dumps(doc))
except ValueError as e:
    print("rejected:", e)
