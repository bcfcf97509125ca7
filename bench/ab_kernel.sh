#!/bin/bash
# A/B comparison of two granfem-bench builds on a shared machine: the kernel
# benchmark alternated between them, so both see the same phases of the host.
#   bench/ab_kernel.sh OLD_BENCH NEW_BENCH [elements=100000] [threads=1] [rounds=10]
# Prints one line per run (build, ns per element-step, best step, element phase,
# triad GB/s, load) and the medians.
set -euo pipefail
a=$1 b=$2 n=${3:-100000} t=${4:-1} rounds=${5:-10}
out=$(mktemp)
for _ in $(seq "$rounds"); do
  for v in A B; do
    bin=$a; [ "$v" = B ] && bin=$b
    "$bin" kernel --element quad4_1pt --elements "$n" --threads "$t" | python3 -c "
import json, sys
d = json.load(sys.stdin)
print('$v', d['ns_per_element_step'], d['ns_per_element_step_best'], d['ns_elements'], d['stream_triad_GBps'], d['loadavg_1min'])"
  done
done | tee "$out"
python3 - "$out" <<'PY'
import statistics, sys
runs = {'A': [], 'B': []}
for line in open(sys.argv[1]):
    v, ns = line.split()[:2]
    runs[v].append(float(ns))
a, b = statistics.median(runs['A']), statistics.median(runs['B'])
print(f"median A {a:.2f} ns, B {b:.2f} ns, B/A {b / a:.3f}; runs <= 12 ns: A {sum(x <= 12 for x in runs['A'])}/{len(runs['A'])}, B {sum(x <= 12 for x in runs['B'])}/{len(runs['B'])}")
PY
rm -f "$out"
