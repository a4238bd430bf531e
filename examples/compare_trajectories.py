#!/usr/bin/env python3
"""Compare two trajectory CSVs in the columns of `gale run --csv`.

    compare_trajectories.py RUN.csv REFERENCE.csv [--tolerance M] [--until T] [--min-samples N]

For every body of REFERENCE.csv, finds the samples of RUN.csv at the same times (within 1e-9 s)
and measures the distance between the two centres of mass (x, y, z, m). Exits 0 when the largest
distance is at most the tolerance (default 1e-9 m), 1 when it is larger or when a body or the
common samples are missing, 2 on unreadable input. Times after --until (s) are left out.
Standard library only.
"""

import argparse
import bisect
import csv
import math
import sys

HEADER = "t,body,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz".split(",")
TIME_MATCH = 1e-9  # s


class InputError(Exception):
    pass


def read_trajectory(path):
    """{body: (sorted times, {time: (x, y, z)})} from one CSV file."""
    bodies = {}
    try:
        with open(path, newline="") as f:
            rows = csv.reader(f)
            header = next(rows, None)
            if header != HEADER:
                raise InputError(f"{path}: header is {header}, expected {','.join(HEADER)}")
            for line, row in enumerate(rows, start=2):
                if len(row) != len(HEADER):
                    raise InputError(f"{path}:{line}: {len(row)} columns, expected {len(HEADER)}")
                try:
                    t, com = float(row[0]), tuple(float(v) for v in row[2:5])
                except ValueError as e:
                    raise InputError(f"{path}:{line}: {e}") from None
                bodies.setdefault(row[1], {})[t] = com
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}") from None
    return {name: (sorted(samples), samples) for name, samples in bodies.items()}


def nearest(times, t):
    """The element of sorted `times` within TIME_MATCH of t, or None."""
    i = bisect.bisect_left(times, t - TIME_MATCH)
    if i < len(times) and abs(times[i] - t) <= TIME_MATCH:
        return times[i]
    return None


def compare_body(run, reference, until):
    """(largest distance, its time, common samples) of one body."""
    run_times, run_samples = run
    ref_times, ref_samples = reference
    worst, worst_t, common = 0.0, None, 0
    for t in ref_times:
        if until is not None and t > until + TIME_MATCH:
            break
        match = nearest(run_times, t)
        if match is None:
            continue
        common += 1
        d = math.dist(run_samples[match], ref_samples[t])
        if not d <= worst:  # also catches NaN
            worst, worst_t = d, t
    return worst, worst_t, common


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run")
    parser.add_argument("reference")
    parser.add_argument("--tolerance", type=float, default=1e-9, help="m (default 1e-9)")
    parser.add_argument("--until", type=float, help="compare samples up to this time only (s)")
    parser.add_argument("--min-samples", type=int, default=10,
                        help="common samples each body needs (default 10)")
    args = parser.parse_args()
    try:
        run = read_trajectory(args.run)
        reference = read_trajectory(args.reference)
    except InputError as e:
        print(f"compare_trajectories: {e}", file=sys.stderr)
        return 2
    if not reference:
        print(f"compare_trajectories: {args.reference} has no samples", file=sys.stderr)
        return 1
    failed = False
    for name in sorted(reference):
        if name not in run:
            print(f"FAIL {name}: in {args.reference} but not in {args.run}")
            failed = True
            continue
        worst, worst_t, common = compare_body(run[name], reference[name], args.until)
        if common < args.min_samples:
            print(f"FAIL {name}: {common} samples at common times, need {args.min_samples}")
            failed = True
        elif not worst <= args.tolerance:
            print(f"FAIL {name}: centres of mass {worst:.3g} m apart at t = {worst_t:.9g} s "
                  f"(tolerance {args.tolerance:g} m, {common} common samples)")
            failed = True
        else:
            print(f"ok   {name}: largest distance {worst:.3g} m over {common} common samples")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
