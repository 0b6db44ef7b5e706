import hashlib, json, sys, glob, os, shutil
import numpy as np
src, dst = sys.argv[1], sys.argv[2]
out = {}
for d in sorted(glob.glob(f"{src}/sim_*")):
    scen = os.path.basename(d)[4:]
    for csv in sorted(glob.glob(f"{d}/*.csv")):
        ctrl = os.path.basename(csv).split("_")[-1][:-4]
        raw = open(csv, "rb").read()
        lines = raw.decode().splitlines()
        header = lines[0].split(",")
        rows = lines[1:]
        picked = list(range(0, len(rows), 1000))
        if picked[-1] != len(rows) - 1: picked.append(len(rows) - 1)
        metrics = json.load(open(csv[:-4] + "_metrics.json"))
        out[f"{scen}/{ctrl}"] = {"sha256": hashlib.sha256(raw).hexdigest(), "rows": len(rows),
            "columns": header, "sampled_rows": {str(i): rows[i] for i in picked},
            "metrics": metrics["metrics"]}
json.dump(out, open(f"{dst}/simulate.json", "w"), indent=1, sort_keys=True)
for preset in ("paper", "realistic"):
    shutil.copy(f"{src}/t1_{preset}/table1.json", f"{dst}/table1_{preset}.json")
check = json.load(open(f"{src}/check.json"))
json.dump(check, open(f"{dst}/check.json", "w"), indent=1)
shutil.copy(f"{src}/sweep40/runs.csv", f"{dst}/sweep40_runs.csv")
