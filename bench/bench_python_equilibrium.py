"""granlc.equilibrium from Python against the same loop in C++ (docs/performance.md).

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_python_equilibrium.py \
        [--points 10000] [--repeat 3] [--cpp build/bench/bench_equilibrium_loop]

Times a numpy loop of granlc.equilibrium(alpha=a) over --points aspect ratios evenly spaced
in [1.5, 5] (the module's direct path: keywords through the command's ParameterSet, the
result as a dict of numpy arrays) and bench_equilibrium_loop doing the same computation and
result in C++. The two alternate --repeat times; prints every run, the medians and the
ratio Python / C++ (target <= 1.2), and checks that both computed the same S2.
"""
import argparse
import json
import statistics
import subprocess
import time

import numpy as np

import granlc

ALPHA_MIN, ALPHA_MAX = 1.5, 5.0


def python_loop(points):
    start = time.perf_counter()
    s2_sum = 0.0
    for a in np.linspace(ALPHA_MIN, ALPHA_MAX, points):
        s2_sum += granlc.equilibrium(alpha=a)["S2"]
    return time.perf_counter() - start, s2_sum


def cpp_loop(program, points):
    out = subprocess.run([program, "--points", str(points), "--alpha-min", str(ALPHA_MIN),
                          "--alpha-max", str(ALPHA_MAX)], check=True, capture_output=True, text=True)
    r = json.loads(out.stdout)
    return r["seconds"], r["s2_sum"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=10000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cpp", default="build/bench/bench_equilibrium_loop")
    args = ap.parse_args()
    py, cpp = [], []
    for i in range(args.repeat):
        c, c_sum = cpp_loop(args.cpp, args.points)
        p, p_sum = python_loop(args.points)
        cpp.append(c)
        py.append(p)
        same = abs(p_sum - c_sum) <= 1e-9 * abs(c_sum)
        print(f"run {i + 1}: C++ {c:.3f} s, Python {p:.3f} s, ratio {p / c:.4f}"
              f"{'' if same else f'  (S2 sums differ: {p_sum!r} vs {c_sum!r})'}", flush=True)
    cm, pm = statistics.median(cpp), statistics.median(py)
    print(f"{args.points} points: median C++ {cm:.3f} s ({cm / args.points * 1e6:.1f} us/call), "
          f"Python {pm:.3f} s ({pm / args.points * 1e6:.1f} us/call)")
    print(f"ratio Python / C++ (medians): {pm / cm:.4f}  (target <= 1.2)")


if __name__ == "__main__":
    main()
