"""Alternates builds of livecanvas_bench on one benchmark and prints each build's fastest and
median time: an A/B on a shared VM, whose noise only ever adds time, so the minimum of many
alternated runs is the figure to compare (docs/benchmarks.md quotes "min / median of N").

    python3 scripts/ab_native_bench.py 'stamps_1080p_100k_ours$' before/livecanvas_bench \
        build/native/bench/livecanvas_bench --rounds 4
"""
import argparse
import csv
import io
import statistics
import subprocess
import sys


def real_times_ms(binary, pattern, repetitions):
    """{benchmark name: [real_time of each repetition, in ms]} of the benchmarks matching pattern."""
    out = subprocess.run([binary, f"--benchmark_filter={pattern}", f"--benchmark_repetitions={repetitions}",
                          "--benchmark_min_time=0.3", "--benchmark_format=csv"],
                         check=True, capture_output=True, text=True).stdout
    if "name," not in out:
        sys.exit(f"{binary}: no benchmark matches {pattern!r}")
    rows = csv.reader(io.StringIO(out[out.index("name,"):]))
    header = next(rows)
    name, real, unit = header.index("name"), header.index("real_time"), header.index("time_unit")
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
    times = {}
    for r in rows:
        if r and not r[name].endswith(("_mean", "_median", "_stddev", "_cv")):
            times.setdefault(r[name], []).append(float(r[real]) * scale[r[unit]])
    return times


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("pattern", help="a --benchmark_filter")
    parser.add_argument("binaries", nargs="+", help="livecanvas_bench builds to compare")
    parser.add_argument("--rounds", type=int, default=4, help="times each build runs, alternating (default 4)")
    parser.add_argument("--repetitions", type=int, default=3, help="repetitions per run (default 3)")
    args = parser.parse_args()
    times = {b: {} for b in args.binaries}
    for _ in range(args.rounds):
        for b in args.binaries:
            for name, t in real_times_ms(b, args.pattern, args.repetitions).items():
                times[b].setdefault(name, []).extend(t)
    for b in args.binaries:
        for name, t in times[b].items():
            print(f"{b} {name}: min {min(t):.4g} ms, median {statistics.median(t):.4g} ms, of {len(t)}")


if __name__ == "__main__":
    main()
