#!/usr/bin/env python3
"""Runs every libFuzzer harness of native/fuzz/ for a set time, from its committed seed corpus
(native/fuzz/corpus/<harness>/, read only) and a working corpus of its own under OUT, and
reports executions, coverage and any crash, leak, timeout or out-of-memory.

    scripts/run_fuzz.py --build build-fuzz [--seconds 60] [--out out/fuzz] [--only NAME] [--timeout 20]
    scripts/run_fuzz.py --build build-fuzz --runs 2000 --seed 1 --out build-fuzz/smoke

The first form explores (a new random seed each time, the working corpus kept between runs).
The second is the smoke run of `make test`: a set number of inputs from a fixed seed and an
empty working corpus, so that it runs nearly the same inputs on every machine (coverage from
worker threads varies a little) and a red CI means the code changed, not that the dice of this
run found an old problem.

Writes OUT/results.json (one entry per harness) and keeps each failing input under
OUT/<harness>/ (libFuzzer's crash-…, leak-…, timeout-…, oom-… files). Exits 1 when any
harness failed.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HARNESSES = ("fuzz_regions", "fuzz_draw_calls", "fuzz_images", "fuzz_meshes", "fuzz_textures")
RSS_LIMIT_MB = 2048   # above this an input counts as an out-of-memory
TIMEOUT_S = 20        # one input running longer counts as a hang


def stats(output):
    """libFuzzer's final figures: executions, coverage (edges), features, corpus size."""
    found = {}
    for key, pattern in (("executions", r"stat::number_of_executed_units:\s*(\d+)"),
                         ("peak_rss_mb", r"stat::peak_rss_mb:\s*(\d+)")):
        m = re.search(pattern, output)
        if m:
            found[key] = int(m.group(1))
    cov = re.findall(r"cov: (\d+) ft: (\d+) corp: (\d+)", output)
    if cov:
        found["coverage_edges"], found["features"], found["corpus"] = (int(v) for v in cov[-1])
    return found


def run(build, name, seconds, out, timeout=TIMEOUT_S, runs=None, seed=None):
    binary = os.path.join(build, "native", "fuzz", name)
    if not os.path.exists(binary):
        return {"name": name, "ok": False, "problem": f"{binary} is not built (make fuzz-build)"}
    seeds = os.path.join(ROOT, "native", "fuzz", "corpus", name)
    work = os.path.join(out, name, "corpus")
    artifacts = os.path.join(out, name) + os.sep
    if runs is not None and os.path.isdir(work):
        shutil.rmtree(work)  # a repeatable run starts from the seed corpus alone
    os.makedirs(work, exist_ok=True)
    # A damaged file may make a reader ask for tens of gigabytes at once. The product's answer
    # (a failed allocation becomes a message) is what is under test, so such a request fails
    # the way it does outside ASan instead of ending the run: malloc returns null above the
    # RSS limit, and libFuzzer's own malloc limit sits above that.
    budget = [f"-runs={runs}"] if runs is not None else [f"-max_total_time={seconds}"]
    if seed is not None:
        budget.append(f"-seed={seed}")
    command = [binary, *budget, f"-rss_limit_mb={RSS_LIMIT_MB}", f"-timeout={timeout}",
               f"-malloc_limit_mb={4 * RSS_LIMIT_MB}",
               "-print_final_stats=1", f"-artifact_prefix={artifacts}", work]
    if os.path.isdir(seeds):
        command.append(seeds)
    suppressions = os.path.join(ROOT, "native", "fuzz", "lsan_suppressions.txt")
    # The textures' leak suppression names an OpenImageIO frame, which only the slow unwinder
    # finds (the library has no frame pointers).
    slow_unwind = ":fast_unwind_on_malloc=0" if name == "fuzz_textures" else ""
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:allocator_may_return_null=1"
               f":max_allocation_size_mb={RSS_LIMIT_MB}" + slow_unwind,
               LSAN_OPTIONS=f"suppressions={suppressions}:print_suppressions=0",
               UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    started = time.monotonic()
    proc = subprocess.run(command, capture_output=True, text=True, env=env)
    output = proc.stdout + proc.stderr
    result = {"name": name, "seconds": round(time.monotonic() - started, 1), **stats(output),
              "ok": proc.returncode == 0}
    if proc.returncode != 0:
        kinds = re.findall(r"ERROR: (?:libFuzzer|AddressSanitizer|LeakSanitizer)[^\n]*|runtime error: [^\n]*", output)
        result["problem"] = kinds[0] if kinds else f"exited with {proc.returncode}"
        result["artifacts"] = sorted(f for f in os.listdir(os.path.join(out, name)) if f != "corpus")
        with open(os.path.join(out, name, "log.txt"), "w") as log:
            log.write(output)
    return result


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build-fuzz")
    parser.add_argument("--seconds", type=int, default=60)
    parser.add_argument("--out", default="out/fuzz")
    parser.add_argument("--only", action="append")
    parser.add_argument("--timeout", type=int, default=TIMEOUT_S, help="seconds one input may run (20)")
    parser.add_argument("--runs", type=int, help="run this many inputs instead of --seconds (repeatable with --seed)")
    parser.add_argument("--seed", type=int, help="libFuzzer's random seed (default: a new one each run)")
    args = parser.parse_args()
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    results = []
    for name in args.only or HARNESSES:
        result = run(args.build, name, args.seconds, out, args.timeout, args.runs, args.seed)
        results.append(result)
        figures = ", ".join(f"{k} {result[k]:,}" for k in ("executions", "coverage_edges", "corpus") if k in result)
        print(f"{'ok  ' if result['ok'] else 'FAIL'} {name} ({result.get('seconds', 0)} s): {figures}"
              + ("" if result["ok"] else f"\n     {result['problem']}; inputs kept in {out}/{name}/"), flush=True)
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(results, f, indent=2)
    failed = [r["name"] for r in results if not r["ok"]]
    print(f"{len(results) - len(failed)} of {len(results)} harnesses ran clean; {out}/results.json")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
