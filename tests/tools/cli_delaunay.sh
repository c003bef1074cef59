#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Smoke tests of tessera-delaunay: the contract's flags, JSON keys and exit codes.
. "$(dirname "$0")/cli_lib.sh"
T="$BIN/tessera-delaunay"

expect_exit 0 "3D uniform random, validated" -- "$T" --random 5000 --seed 3 --validate --quiet --stats-json "$WORK/u.json"
json_check "$WORK/u.json" "all(k in j for k in ['dim','input_points','vertices','hidden_points','duplicates','finite_cells','seconds_insert','seconds_total','peak_rss_bytes','valid','predicates'])" "stats keys of the contract"
json_check "$WORK/u.json" "j['dim']==3 and j['input_points']==5000 and j['vertices']==5000 and j['valid'] is True and j['finite_cells']>5000*5" "3D counts"
json_check "$WORK/u.json" "all(set(v)>={'calls','filter_failures','exact'} for v in j['predicates'].values()) and j['predicates']['orient3d']['calls']>0" "predicate counters"
json_check "$WORK/u.json" "j['triangulation_filters']['insphere']['calls']>0" "in-line filter counters"

expect_exit 0 "3D grid (degenerate: cospherical and coplanar subsets)" -- "$T" --random 1000 --distribution grid --validate --quiet --stats-json "$WORK/g.json"
json_check "$WORK/g.json" "j['vertices']==1000 and j['valid'] is True" "grid triangulated"
json_check "$WORK/g.json" "j['triangulation_filters']['insphere']['perturbed']>0" "grid: cospherical zeros decided by the perturbation"
expect_exit 0 "3D sphere" -- "$T" --random 2000 --distribution sphere --validate --quiet
expect_exit 0 "3D weighted gaussian" -- "$T" --random 3000 --distribution gaussian --weighted --max-weight 1e-3 --validate --quiet --stats-json "$WORK/w.json"
json_check "$WORK/w.json" "j['vertices']+j['hidden_points']+j['duplicates']==3000 and j['valid'] is True" "weighted accounting"
json_check "$WORK/w.json" "j['triangulation_filters']['power_test3']['calls']>0 and j['triangulation_filters']['insphere']['calls']==0" "weighted: power-test counters"
expect_exit 0 "4D uniform, validated" -- "$T" --dim 4 --random 800 --validate --quiet --stats-json "$WORK/d4.json"
json_check "$WORK/d4.json" "j['dim']==4 and j['vertices']==800 and j['valid'] is True" "4D counts"
expect_exit 0 "4D weighted" -- "$T" --dim 4 --random 500 --weighted --max-weight 1e-2 --validate --quiet

# Files: input, duplicates, output.
printf '# a tetrahedron and a duplicate\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0\n0.2 0.2 0.2\n' > "$WORK/pts.xyz"
expect_exit 0 "--input with a duplicate, --out" -- "$T" --input "$WORK/pts.xyz" --validate --quiet --out "$WORK/pts.cells" --stats-json "$WORK/f.json"
json_check "$WORK/f.json" "j['input_points']==6 and j['vertices']==5 and j['duplicates']==1" "duplicate merged and counted"
[ "$(grep -c '^c ' "$WORK/pts.cells")" -ge 4 ] && echo "ok: cells written" || { echo "FAIL: cells not written"; failures=$((failures+1)); }
# Cells refer to input indices: every cell is positively oriented with the input coordinates and
# no cell uses the duplicate (input index 4, merged into index 1).
if python3 - "$WORK/pts.cells" <<'PY'
import sys
V=[];C=[]
for line in open(sys.argv[1]):
    t=line.split()
    if not t or t[0].startswith('#'): continue
    if t[0]=='v': V.append([float(x) for x in t[1:]])
    if t[0]=='c': C.append([int(x) for x in t[1:]])
def det(a,b,c,d):
    u=[b[i]-a[i] for i in range(3)];v=[c[i]-a[i] for i in range(3)];w=[d[i]-a[i] for i in range(3)]
    return u[0]*(v[1]*w[2]-v[2]*w[1])-u[1]*(v[0]*w[2]-v[2]*w[0])+u[2]*(v[0]*w[1]-v[1]*w[0])
ok=all(det(*[V[i] for i in c])>0 for c in C) and all(4 not in c for c in C)
vol=sum(det(*[V[i] for i in c]) for c in C)/6
sys.exit(0 if ok and abs(vol-1/6)<1e-12 else 1)
PY
then echo "ok: cells use input indices, positive, fill the hull"; else echo "FAIL: cells do not refer to input points correctly"; failures=$((failures+1)); fi

# Bad input: one line on stderr, exit 2.
printf '0 0 0\n1 0 0\n0 1 0\n1 1 0\n2 3 0\n' > "$WORK/flat.xyz"
expect_exit 2 "all points coplanar" -- "$T" --input "$WORK/flat.xyz" --quiet
expect_stderr "plane" "coplanar message"
printf '0 0 0\n1 nan 0\n' > "$WORK/nan.xyz"
expect_exit 2 "NaN coordinate" -- "$T" --input "$WORK/nan.xyz" --quiet
expect_stderr "nan.xyz:2" "NaN message names file and line"
: > "$WORK/empty.xyz"
expect_exit 2 "empty file" -- "$T" --input "$WORK/empty.xyz" --quiet
expect_stderr "empty" "empty message"
expect_exit 2 "missing file" -- "$T" --input "$WORK/nope.xyz" --quiet
expect_exit 2 "unknown distribution" -- "$T" --random 10 --distribution cubic --quiet
expect_stderr "cubic" "distribution message"
expect_exit 2 "bad --dim" -- "$T" --random 10 --dim 5 --quiet
expect_exit 2 "no input" -- "$T" --quiet
expect_exit 2 "unknown flag" -- "$T" --random 10 --frobnicate
# Caught bugs: a negative count wrapped to a huge size_t (internal error, exit 1), and a count
# too large for memory died with "out of memory" (exit 1) after allocating.
expect_exit 2 "negative --random" -- "$T" --random -5 --quiet
expect_stderr "expected a positive integer, got '-5'" "negative count message"
expect_exit 2 "zero --random" -- "$T" --random 0 --quiet
expect_exit 2 "--random beyond memory" -- "$T" --random 5000000000000 --quiet
expect_stderr "need about .* GiB for a 3D triangulation, usable memory is" "memory message"
# Bad-input campaign (helper-41): CLI11 wrapped '--seed -1' and saturated a count beyond 2^64
# to 18446744073709551615 silently; the coplanar message did not name the input file.
expect_exit 2 "negative --seed" -- "$T" --random 10 --seed -1 --quiet
expect_stderr "expected a non-negative integer, got '-1'" "negative seed message"
expect_exit 2 "--random beyond 2^64" -- "$T" --random 99999999999999999999999 --quiet
expect_stderr "'99999999999999999999999' is out of range" "count out of range message"
expect_exit 2 "coplanar input names the file" -- "$T" --input "$WORK/flat.xyz" --quiet
expect_stderr "flat.xyz: .*plane" "coplanar message names the file"
finish
