"""Drive `hoist evaluate` from Python (pymoo, OpenMDAO or a plain loop).

    python3 studies/drivers/pymoo_evaluate.py 4108 43.88

writes a JSON parameters file, runs the engine and prints the responses.
Needs only the Python standard library and `hoist` on PATH (or
HOIST=target/release/hoist). Wrap `evaluate` in a pymoo `ElementwiseProblem`
with F = [cost] and G = [amplitude_excess_mm, ...] (feasible at G <= 0).
"""

import json
import os
import subprocess
import sys
import tempfile

HOIST = os.environ.get("HOIST", "hoist")
STUDY = "studies/p16-reproduction.toml"


def evaluate(added_preload_kg, catenary_length_m, threshold_mm=50.0):
    with tempfile.TemporaryDirectory() as d:
        params = os.path.join(d, "params.json")
        results = os.path.join(d, "results.json")
        with open(params, "w") as f:
            json.dump({"variables": {"added_preload_kg": added_preload_kg,
                                     "catenary_length_m": catenary_length_m}}, f)
        run = subprocess.run([HOIST, "-q", "evaluate", STUDY, params, results,
                              "--threshold-mm", str(threshold_mm)])
        if run.returncode == 2:
            raise ValueError("invalid input (see the message above)")
        with open(results) as f:
            return json.load(f)


if __name__ == "__main__":
    r = evaluate(float(sys.argv[1]), float(sys.argv[2]))
    print(json.dumps(r["responses"], indent=2), "feasible:", r["feasible"])
