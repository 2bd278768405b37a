"""Runs the atheris harness (harness.py) for N inputs and prints what it found:
inputs tried, crashes, hangs (an input running > 5 s), and the coverage gained over the
seed corpus (every folder of tests/fuzz/corpus/, one per target). Used by benchmarks/fuzz.sh; libFuzzer stops at its first finding, so the run
is restarted until N inputs are spent (findings land in the artifact folder).

    python tests/fuzz/run_fuzz.py N [--seed S] [--work DIR] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent

_STATUS = re.compile(r"^#(\d+)\s+(\w+)\s+cov: (\d+) ft: (\d+)")
_DONE = re.compile(r"^Done (\d+) runs")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("inputs", type=int, help="inputs to try in all")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--work", default="build/fuzz", help="working corpus and findings")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    if args.inputs <= 0:
        ap.error("inputs must be > 0")
    work = Path(args.work).resolve()
    corpus, artifacts = work / "corpus", work / "findings"
    corpus.mkdir(parents=True, exist_ok=True)
    artifacts.mkdir(parents=True, exist_ok=True)
    for folder in sorted((HERE / "corpus").iterdir()):  # a folder per target, names by folder
        for p in folder.iterdir():
            shutil.copyfile(p, corpus / f"{folder.name}-{p.name}")
    env = dict(os.environ, PYTHONPATH=str(HERE))
    tried, rounds, first_cov, last_cov, last_ft = 0, 0, None, 0, 0
    before = set(os.listdir(artifacts))
    start = time.monotonic()
    while tried < args.inputs:
        rounds += 1
        cmd = [sys.executable, str(HERE / "harness.py"), f"-runs={args.inputs - tried}",
               f"-seed={args.seed + rounds - 1}", "-timeout=5", "-rss_limit_mb=4096",
               "-print_final_stats=1", f"-artifact_prefix={artifacts}/", str(corpus)]
        p = subprocess.run(cmd, capture_output=True, text=True, env=env)
        done, last_seen = None, 0
        for line in p.stderr.splitlines():
            m = _STATUS.match(line)
            if m:
                last_seen = int(m.group(1))
                if m.group(2) == "INITED" and first_cov is None:
                    first_cov = int(m.group(3))
                last_cov, last_ft = max(last_cov, int(m.group(3))), max(last_ft, int(m.group(4)))
            m = _DONE.match(line)
            if m:
                done = int(m.group(1))
        ran = done if done is not None else last_seen
        if p.returncode != 0 and ran == 0:
            ran = 1  # a finding before the first status line still used an input
        if p.returncode != 0 and done is None and "ERROR" not in p.stderr and \
                "Uncaught Python exception" not in p.stderr:
            sys.stderr.write(p.stderr[-3000:])
            print("fuzz: the harness failed to run", file=sys.stderr)
            return 2
        tried += ran
    new = sorted(set(os.listdir(artifacts)) - before)
    crashes = [n for n in new if n.startswith(("crash-", "oom-", "leak-"))]
    hangs = [n for n in new if n.startswith(("timeout-", "slow-unit-"))]
    report = {"inputs_tried": tried, "crashes": len(crashes), "hangs_over_5s": len(hangs),
              "coverage_seed_corpus": first_cov, "coverage_final": last_cov,
              "new_coverage": (last_cov - first_cov) if first_cov is not None else None,
              "features_final": last_ft, "restarts": rounds - 1,
              "seconds": round(time.monotonic() - start, 1), "findings": str(artifacts)}
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(f"inputs tried   {tried}")
        print(f"crashes        {len(crashes)}" + (f"  ({', '.join(crashes[:5])})" if crashes else ""))
        print(f"hangs (> 5 s)  {len(hangs)}" + (f"  ({', '.join(hangs[:5])})" if hangs else ""))
        print(f"coverage       {first_cov} edges from the seed corpus -> {last_cov} "
              f"(+{report['new_coverage']} new), {last_ft} features")
        print(f"time           {report['seconds']} s, {rounds - 1} restarts after findings")
        print(f"findings in    {artifacts} (copy real ones to tests/fuzz/crashes/)")
    return 1 if crashes or hangs else 0


if __name__ == "__main__":
    sys.exit(main())
