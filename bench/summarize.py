#!/usr/bin/env python3
"""Turns the JSON of domus_bench into the Markdown tables of docs/benchmarks.md.

usage: taskset -c 0 build-bench/bin/domus_bench --benchmark_out=bench.json \
           --benchmark_out_format=json
       python3 bench/summarize.py bench.json
"""
import json
import sys


def main(path):
    with open(path) as f:
        data = json.load(f)
    medians = {}  # (benchmark, frame) -> run
    for run in data["benchmarks"]:
        if run.get("aggregate_name") != "median" or run.get("error_occurred"):
            continue
        bench, frame = run["run_name"].split("/")[:2]
        medians[(bench, frame)] = run
    frames = sorted({frame for _, frame in medians}, key=lambda s: (s != "office1", s))
    ctx = data["context"]
    print(f"run {ctx['date']}, {ctx['num_cpus']} x {ctx['mhz_per_cpu']} MHz, "
          f"load average {', '.join(f'{x:.2f}' for x in ctx.get('load_avg', []))}")
    for frame in frames:
        ours = medians.get(("domus_extract", frame))
        print(f"\n### {frame}\n")
        print("| benchmark | median wall [ms] | median CPU [ms] | wall / domus_extract | result |")
        print("|---|---:|---:|---:|---|")
        for (bench, fr), run in medians.items():
            if fr != frame:
                continue
            ratio = f"{run['real_time'] / ours['real_time']:.1f}" if ours else "-"
            result = ", ".join(f"{k} {run[k]:.0f}" for k in
                               ("planes", "inliers", "horizontal", "vertical", "legs") if k in run)
            print(f"| `{bench}` | {run['real_time']:.1f} | {run['cpu_time']:.1f} | {ratio} | {result} |")
        if ours:
            stages = sorted(k for k in ours if k.startswith("s") and k.endswith("_ms")
                            and k[1].isdigit())
            print("\n| stage of domus_extract | median [ms] | share |")
            print("|---|---:|---:|")
            total = ours["stages_total_ms"]
            for k in stages:
                name = k.split("_", 1)[1][:-3]
                print(f"| {name} | {ours[k]:.2f} | {100 * ours[k] / total:.0f} % |")
            print(f"| total (Extraction::total_ms) | {total:.2f} | |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
