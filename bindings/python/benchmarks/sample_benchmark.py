"""Sampling benchmark (issue 19's target): Python Plan.sample of 10^6 times against C++ Plan::sample of the same
times, in one run of one process, interleaved round by round. Prints medians and the CPU.

    PYTHONPATH=build/python /usr/bin/python3 bindings/python/benchmarks/sample_benchmark.py [--repeats 11]

Four measurements on scenarios/thesis.yaml, 10^6 times spread evenly over the plan (both ends included):
  cpp_fresh    C++ Plan::sample(times) returning a new PlanSamples (timed in C++: walkrun._walkrun._time_cpp_sample)
  python_fresh Python plan.sample(times): a new walkrun.Samples each call (time.perf_counter around the call)
  cpp_reuse    C++ Plan::sample(times, out) into one PlanSamples kept across calls (timed in C++)
  python_reuse Python plan.sample(times, out=s) into one walkrun.Samples kept across calls
A fresh result's previous one is freed outside the timing on both sides.
"""
import argparse
import pathlib
import statistics
import sys
import time

import numpy as np

import walkrun
from walkrun import _walkrun


def cpu_model():
    for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "unknown"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=11)
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--scenario", default=str(pathlib.Path(__file__).resolve().parents[3] / "scenarios" / "thesis.yaml"))
    a = ap.parse_args()

    plan = walkrun.plan(a.scenario)
    times = plan.duration * np.arange(a.n) / (a.n - 1)
    res = {k: [] for k in ("cpp_fresh", "python_fresh", "cpp_reuse", "python_reuse")}
    kept = plan.sample(times)  # warm-up, and the storage python_reuse overwrites
    kept_cpp = plan.sample(times)  # the storage cpp_reuse overwrites (from C++, without Python in the timing)
    for _ in range(a.repeats):
        res["cpp_fresh"] += _walkrun._time_cpp_sample(plan, times, 1)
        t0 = time.perf_counter()
        s = plan.sample(times)
        res["python_fresh"].append(time.perf_counter() - t0)
        del s
        res["cpp_reuse"] += _walkrun._time_cpp_sample(plan, times, 1, kept_cpp)
        t0 = time.perf_counter()
        plan.sample(times, out=kept)
        res["python_reuse"].append(time.perf_counter() - t0)
    # Sanity: the timed Python result is the C++ result (equal to trajectory.csv, tests/test_sample.py).
    assert np.array_equal(kept.com, plan.sample(times).com) and np.array_equal(kept_cpp.leg_force, kept.leg_force)

    med = {k: statistics.median(v) for k, v in res.items()}
    print(f"walkrun {walkrun.__version__} ({_walkrun.revision}), {sys.executable} {sys.version.split()[0]}, "
          f"numpy {np.__version__}")
    print(f"CPU: {cpu_model()}; scenario {pathlib.Path(a.scenario).name} ({plan.duration:.3f} s, "
          f"{len(plan.phases)} phases); {a.n} times; medians of {a.repeats} interleaved rounds")
    for k in res:
        print(f"  {k:13s} {med[k] * 1e3:9.1f} ms  = {med[k] / a.n * 1e9:6.1f} ns/sample   "
              f"(min {min(res[k]) * 1e3:.1f}, max {max(res[k]) * 1e3:.1f} ms)")
    for kind in ("fresh", "reuse"):
        ratio = med[f"python_{kind}"] / med[f"cpp_{kind}"]
        print(f"  python/C++ ({kind}): {ratio:.3f}  target <= 2: {'met' if ratio <= 2.0 else 'NOT met'}")


if __name__ == "__main__":
    main()
