#!/usr/bin/env python3
"""One Markdown table of the median of every benchmark in Google Benchmark JSON files."""
import json
import sys

UNITS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}

rows = []
for path in sys.argv[1:]:
    with open(path) as f:
        data = json.load(f)
    for b in data.get("benchmarks", []):
        if b.get("aggregate_name", "median") != "median":
            continue
        name = b.get("run_name", b["name"])
        if b.get("error_occurred"):
            rows.append((name, None, "skipped: " + b.get("error_message", "")))
            continue
        ms = b["real_time"] * UNITS.get(b.get("time_unit", "ns"), 1e-6)
        counters = {k: v for k, v in b.items()
                    if k not in {"name", "run_name", "run_type", "repetitions", "repetition_index",
                                 "threads", "iterations", "real_time", "cpu_time", "time_unit",
                                 "aggregate_name", "aggregate_unit", "family_index",
                                 "per_family_instance_index", "label", "error_occurred",
                                 "error_message"} and isinstance(v, (int, float))}
        extra = ", ".join(f"{k}={v:.4g}" for k, v in sorted(counters.items()))
        rows.append((name, ms, extra))

print("| benchmark | median (ms) | counters |")
print("|---|---:|---|")
for name, ms, extra in rows:
    median = "-" if ms is None else f"{ms:.4g}"
    print(f"| {name} | {median} | {extra} |")
