#!/usr/bin/env python3
"""CPU and wall time of starting microsteer-cli, against microsteer-cli-full in the same run.

    scripts/bench-startup.py [BUILD_DIR] [--runs N] [--image FILE]

Runs each command line N times (interleaved, so load changes hit both alike) and prints the
median user+sys CPU seconds and wall seconds of each, and the ratio front / full. `--image`
adds `detect FILE` (one PNG or TIFF frame, as a batch user calls it per file).
"""
import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time


def cost(argv):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build", nargs="?", default="build")
    parser.add_argument("--runs", type=int, default=30)
    parser.add_argument("--image", help="a PNG/TIFF frame for the detect case")
    args = parser.parse_args()
    cli_dir = os.path.join(args.build, "src", "cli")
    front = os.path.join(cli_dir, "microsteer-cli")
    full = os.path.join(cli_dir, "microsteer-cli-full")
    for exe in (front, full):
        if not os.access(exe, os.X_OK):
            sys.exit(f"bench-startup: {exe} is not built (build the microsteer-cli target)")
    out = os.path.join(tempfile.mkdtemp(prefix="microsteer-startup-"), "out.csv")
    cases = [("detect --help", ["detect", "--help"])]
    if args.image:
        cases.append((f"detect {os.path.basename(args.image)}",
                      ["detect", args.image, "--quiet", "--out", out]))
    print(f"{'command':<28} {'front cpu s':>12} {'full cpu s':>11} {'ratio':>6} "
          f"{'front wall s':>13} {'full wall s':>12}")
    for name, tail in cases:
        samples = {front: [], full: []}
        for _ in range(args.runs):
            for exe in (front, full):
                samples[exe].append(cost([exe] + tail))
        f_cpu = statistics.median(c for c, _ in samples[front])
        g_cpu = statistics.median(c for c, _ in samples[full])
        f_wall = statistics.median(w for _, w in samples[front])
        g_wall = statistics.median(w for _, w in samples[full])
        print(f"{name:<28} {f_cpu:>12.4f} {g_cpu:>11.4f} {f_cpu / g_cpu:>6.3f} "
              f"{f_wall:>13.4f} {g_wall:>12.4f}")


if __name__ == "__main__":
    main()
