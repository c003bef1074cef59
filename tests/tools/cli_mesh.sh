#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Smoke tests of tessera-mesh and tessera-quality: domains, outputs, contract keys, exit codes.
. "$(dirname "$0")/cli_lib.sh"
M="$BIN/tessera-mesh"
Q="$BIN/tessera-quality"

expect_exit 0 "--list-implicit" -- "$M" --list-implicit
for name in sphere ellipsoid torus tangle genus2 two-spheres; do
  grep -q "^$name " "$WORK/last.out" || { echo "FAIL: --list-implicit lacks $name"; failures=$((failures+1)); }
done

expect_exit 0 "sphere surface" -- "$M" --implicit sphere --facet-size 0.1 --facet-distance 0.01 --surface-only --quiet --out "$WORK/sphere.off" --stats-json "$WORK/s.json"
json_check "$WORK/s.json" "all(k in j for k in ['vertices','surface_facets','cells','components','euler_characteristic','manifold','watertight','min_facet_angle_deg','max_surface_distance','seconds_total','seconds_refine','seconds_optimize','peak_rss_bytes','status'])" "surface stats keys of the contract"
json_check "$WORK/s.json" "j['components']==1 and j['euler_characteristic']==2 and j['manifold'] and j['watertight'] and j['status']=='done' and j['min_facet_angle_deg']>=30" "sphere topology and angle"
# Without --max-vertices the budget is what fits in memory (2 KiB per vertex, 80%), at most 50M.
json_check "$WORK/s.json" "0 < j['max_vertices'] <= 50000000 and j['max_vertices'] <= 0.8 * __import__('os').sysconf('SC_PHYS_PAGES') * __import__('os').sysconf('SC_PAGE_SIZE') / 2048 + 1" "default vertex budget fits in memory"
expect_exit 0 "sphere surface, vertex budget" -- "$M" --implicit sphere --facet-size 0.02 --facet-distance 0.002 --surface-only --quiet --max-vertices 300 --stats-json "$WORK/sb.json"
json_check "$WORK/sb.json" "j['status']=='vertex budget' and j['max_vertices']==300 and j['vertices']<=300" "--max-vertices stops refinement"
# Caught bugs: "--max-vertices -1" wrapped to a huge size_t, and the budget test
# (vertices >= budget + far vertices) wrapped with it, stopping at once with status 'vertex
# budget' (exit 0); 0 did the same; negative or NaN time limits were taken as "no limit"; a
# radius-edge bound below the regular tetrahedron's could never be met (ran until the budget).
expect_exit 2 "negative --max-vertices" -- "$M" --implicit sphere --facet-size 0.2 --quiet --max-vertices -1
expect_stderr "expected a positive integer, got '-1'" "vertex budget message"
expect_exit 2 "zero --max-vertices" -- "$M" --implicit sphere --facet-size 0.2 --quiet --max-vertices 0
expect_exit 2 "negative --max-seconds" -- "$M" --implicit sphere --facet-size 0.2 --quiet --max-seconds -1
expect_stderr "time budget = -1" "time budget message"
expect_exit 2 "NaN --optimize-max-seconds" -- "$M" --implicit sphere --facet-size 0.2 --quiet --optimize odt --optimize-max-seconds nan
expect_stderr "optimize: time limit = nan" "optimizer time limit message"
expect_exit 2 "radius-edge ratio below the regular tetrahedron's" -- "$M" --implicit sphere --facet-size 0.2 --quiet --cell-radius-edge-ratio 0.5
expect_stderr "sqrt\(6\)/4" "radius-edge ratio message"
expect_exit 0 "radius-edge ratio 1.5 with a budget: warned, stopped" -- "$M" --implicit sphere --facet-size 0.2 --facet-distance 0.02 --quiet --cell-radius-edge-ratio 1.5 --max-vertices 2000
expect_stderr "< 2: refinement may not terminate" "termination warning"
[ -s "$WORK/sphere.off" ] && echo "ok: .off written" || { echo "FAIL: no .off"; failures=$((failures+1)); }

expect_exit 0 "two spheres" -- "$M" --implicit two-spheres --facet-size 0.08 --facet-distance 0.008 --surface-only --quiet --stats-json "$WORK/two.json"
json_check "$WORK/two.json" "j['components']==2 and j['euler_characteristic']==4" "two components"
expect_exit 0 "tangle with no size criterion (default size keeps the topology)" -- "$M" --implicit tangle --surface-only --quiet --stats-json "$WORK/tg.json"
json_check "$WORK/tg.json" "j['components']==1 and j['euler_characteristic']==-8 and j['manifold']" "tangle genus 5 by default"
expect_exit 0 "torus expression" -- "$M" --implicit-expr "(sqrt(x^2+y^2)-0.7)^2+z^2-0.09" --bounding-radius 1.2 --facet-size 0.08 --facet-distance 0.008 --surface-only --quiet --stats-json "$WORK/te.json"
json_check "$WORK/te.json" "j['components']==1 and j['euler_characteristic']==0 and j['manifold']" "torus from an expression"

expect_exit 0 "sphere volume" -- "$M" --implicit sphere --facet-size 0.15 --facet-distance 0.015 --cell-size 0.15 --quiet --out "$WORK/ball.mesh" --stats-json "$WORK/v.json"
json_check "$WORK/v.json" "all(k in j for k in ['min_dihedral_deg','max_dihedral_deg','cells_below_10deg','max_radius_edge_ratio','volume','labels']) and j['cells']>0 and abs(j['volume']-4.18879)/4.18879<0.05" "volume keys and sphere volume"
expect_exit 0 "tessera-quality on the written mesh" -- "$Q" "$WORK/ball.mesh" --stats-json "$WORK/q.json" --histogram "$WORK/h.svg"
json_check "$WORK/q.json" "j['cells']>0 and j['inverted_cells']==0 and sum(j['dihedral_histogram'])==6*j['cells']" "quality of the written mesh"
grep -q "<svg" "$WORK/h.svg" && echo "ok: histogram svg" || { echo "FAIL: no svg"; failures=$((failures+1)); }
expect_exit 0 "volume to .vtu" -- "$M" --implicit sphere --facet-size 0.2 --facet-distance 0.02 --cell-size 0.2 --quiet --out "$WORK/ball.vtu"
expect_exit 0 "volume to .msh" -- "$M" --implicit sphere --facet-size 0.2 --facet-distance 0.02 --cell-size 0.2 --quiet --out "$WORK/ball.msh"

# A closed triangle surface: a regular octahedron, volume-meshed.
cat > "$WORK/octa.off" <<'EOT'
OFF
6 8 0
1 0 0
-1 0 0
0 1 0
0 -1 0
0 0 1
0 0 -1
3 0 2 4
3 2 1 4
3 1 3 4
3 3 0 4
3 2 0 5
3 1 2 5
3 3 1 5
3 0 3 5
EOT
expect_exit 0 "closed surface file, surface only" -- "$M" --surface "$WORK/octa.off" --facet-size 0.2 --facet-distance 0.02 --surface-only --quiet --stats-json "$WORK/o.json"
json_check "$WORK/o.json" "j['components']==1 and j['euler_characteristic']==2 and j['watertight']" "octahedron topology"

# A labeled image (NRRD raw, uint8): a ball of label 1 in a 24^3 image.
python3 - "$WORK/ball.nrrd" <<'PY'
import sys
n=24
data=bytes(1 if (i-11.5)**2+(j-11.5)**2+(k-11.5)**2 < 8**2 else 0 for k in range(n) for j in range(n) for i in range(n))
with open(sys.argv[1],'wb') as f:
    f.write(b"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 24 24 24\nspacings: 1 1 1\nencoding: raw\n\n")
    f.write(data)
PY
expect_exit 0 "labeled image" -- "$M" --image "$WORK/ball.nrrd" --facet-size 2 --facet-distance 0.5 --cell-size 2 --quiet --stats-json "$WORK/img.json"
json_check "$WORK/img.json" "j['cells']>0 and '1' in j['labels']" "image labels"

# Bad input: exit 2 and a one-line message that names the problem.
expect_exit 2 "unknown implicit" -- "$M" --implicit blob --quiet
expect_stderr "blob" "unknown implicit is named"
expect_exit 2 "bad expression" -- "$M" --implicit-expr "x^2+*y" --bounding-radius 2 --quiet
expect_stderr "position 4" "parse error points at the character (first line; a caret line follows)" multi
expect_exit 2 "bounding radius too small" -- "$M" --implicit-expr "x^2+y^2+z^2-1" --bounding-radius 0.5 --quiet
expect_stderr "bounding sphere" "bounding radius message"
expect_exit 2 "expression without radius" -- "$M" --implicit-expr "x^2+y^2+z^2-1" --quiet
head -n 8 "$WORK/octa.off" > "$WORK/trunc.off"
expect_exit 2 "truncated surface file" -- "$M" --surface "$WORK/trunc.off" --quiet
printf 'OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n' > "$WORK/open.off"
expect_exit 2 "open surface" -- "$M" --surface "$WORK/open.off" --quiet
expect_stderr "edge|open|boundary" "open surface names an edge"
expect_exit 2 "no domain" -- "$M" --facet-size 0.1 --quiet
expect_exit 2 "two domains" -- "$M" --implicit sphere --surface "$WORK/octa.off" --quiet
expect_exit 2 "bad output extension" -- "$M" --implicit sphere --out "$WORK/x.png" --quiet
expect_exit 2 "bad facet angle" -- "$M" --implicit sphere --facet-angle 75 --quiet
printf 'NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n\n' > "$WORK/short.nrrd"
expect_exit 2 "truncated image" -- "$M" --image "$WORK/short.nrrd" --quiet
# Several nested closed surfaces as several labels: an octahedron inside another.
python3 - "$WORK" <<'PY'
import sys
V=[(1,0,0),(-1,0,0),(0,1,0),(0,-1,0),(0,0,1),(0,0,-1)]
F=[(0,2,4),(2,1,4),(1,3,4),(3,0,4),(2,0,5),(1,2,5),(3,1,5),(0,3,5)]
def octa(name, s, c):
    with open(sys.argv[1] + "/" + name, "w") as f:
        f.write("OFF\n6 8 0\n")
        for v in V: f.write("%r %r %r\n" % tuple(c[i] + s * v[i] for i in range(3)))
        for t in F: f.write("3 %d %d %d\n" % t)
octa("inner.off", 0.4, (0.1, 0, 0)); octa("cross.off", 0.6, (0.8, 0, 0))
PY
expect_exit 0 "two nested surfaces" -- "$M" --surface "$WORK/octa.off" --surface "$WORK/inner.off" --facet-size 0.1 --facet-distance 0.01 --cell-size 0.1 --quiet --stats-json "$WORK/nest.json"
# Exact: outer octahedron 4/3, inner 4/3 * 0.4^3 = 0.08533.
json_check "$WORK/nest.json" "sorted(j['labels'])==['1','2'] and j['components']==2 and j['watertight'] and abs(j['labels']['2']['volume']-0.085333)<0.1*0.085333 and abs(j['labels']['1']['volume']-(4/3-0.085333))<0.05*4/3" "nested surfaces: two labels with the shell and inner volumes"
expect_exit 2 "crossing surfaces" -- "$M" --surface "$WORK/octa.off" --surface "$WORK/cross.off" --quiet
expect_stderr "intersect" "crossing surfaces are named"

# Per-label cell size: label 2 (inner ball) at 1 voxel, label 1 at 4.
python3 - "$WORK/two.nrrd" <<'PY'
import sys
n=40
def lab(i,j,k):
    r2=(i-19.5)**2+(j-19.5)**2+(k-19.5)**2
    return 2 if r2 < 7**2 else (1 if r2 < 17**2 else 0)
with open(sys.argv[1],'wb') as f:
    f.write(b"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 40 40 40\nspacings: 1 1 1\nencoding: raw\n\n")
    f.write(bytes(lab(i,j,k) for k in range(n) for j in range(n) for i in range(n)))
PY
expect_exit 0 "image, uniform size" -- "$M" --image "$WORK/two.nrrd" --facet-size 4 --cell-size 4 --quiet --stats-json "$WORK/lu.json"
expect_exit 0 "--label-cell-size 2:1" -- "$M" --image "$WORK/two.nrrd" --facet-size 4 --cell-size 4 --label-cell-size 2:1 --quiet --stats-json "$WORK/ls.json"
python3 - "$WORK/lu.json" "$WORK/ls.json" <<'PY' && echo "ok: label 2 at least 10x denser than with the uniform size" || { echo "FAIL: --label-cell-size did not densify label 2"; failures=$((failures+1)); }
import json,sys
u,g=(json.load(open(p))['labels'] for p in sys.argv[1:3])
d=lambda l,k: l[k]['cells']/l[k]['volume']
sys.exit(0 if d(g,'2')>=10*d(u,'2') and d(g,'1')<d(g,'2')/5 else 1)
PY
printf '# label size\n2 1\n\n1 3  # the shell\n' > "$WORK/sizes.txt"
expect_exit 0 "--label-cell-size-file" -- "$M" --image "$WORK/two.nrrd" --facet-size 4 --cell-size 4 --label-cell-size-file "$WORK/sizes.txt" --quiet --stats-json "$WORK/lf.json"
json_check "$WORK/lf.json" "j['labels']['2']['cells']/j['labels']['2']['volume'] > 5*j['labels']['1']['cells']/j['labels']['1']['volume']" "file sizes applied"
for bad in "2" "a:1" "1:-2" "0:1" "2:1x" ":3"; do
  expect_exit 2 "malformed --label-cell-size $bad" -- "$M" --image "$WORK/two.nrrd" --label-cell-size "$bad" --quiet
  expect_stderr "label-cell-size" "malformed --label-cell-size $bad is named"
done
expect_exit 2 "label given twice" -- "$M" --image "$WORK/two.nrrd" --label-cell-size 2:1 --label-cell-size 2:3 --quiet
expect_stderr "twice" "duplicate label message"
printf '2 1\n1 x\n' > "$WORK/badsizes.txt"
expect_exit 2 "malformed size file" -- "$M" --image "$WORK/two.nrrd" --label-cell-size-file "$WORK/badsizes.txt" --quiet
expect_stderr "badsizes.txt:2" "size file error names the line"
expect_exit 2 "missing size file" -- "$M" --image "$WORK/two.nrrd" --label-cell-size-file "$WORK/none.txt" --quiet
expect_exit 0 "trilinear label interpolation" -- "$M" --image "$WORK/two.nrrd" --image-interpolation trilinear --facet-size 4 --facet-distance 0.4 --cell-size 4 --quiet --stats-json "$WORK/tri.json"
json_check "$WORK/tri.json" "sorted(j['labels'])==['1','2'] and j['components']==2 and j['manifold'] and abs(j['labels']['2']['volume']-4/3*3.14159*7**3)<0.1*4/3*3.14159*7**3" "trilinear image: two labels, inner ball volume"
# Trilinear is the default: the same mesh without the flag; nearest meshes the voxel faces.
expect_exit 0 "default label interpolation" -- "$M" --image "$WORK/two.nrrd" --facet-size 4 --facet-distance 0.4 --cell-size 4 --quiet --stats-json "$WORK/tri_default.json"
json_check "$WORK/tri_default.json" "j['vertices']==json.load(open('$WORK/tri.json'))['vertices'] and j['cells']==json.load(open('$WORK/tri.json'))['cells'] and j['image_interpolation']=='trilinear'" "default label function is trilinear"
expect_exit 0 "nearest label interpolation" -- "$M" --image "$WORK/two.nrrd" --image-interpolation nearest --facet-size 4 --facet-distance 0.4 --cell-size 4 --quiet --stats-json "$WORK/nearest.json"
json_check "$WORK/nearest.json" "sorted(j['labels'])==['1','2'] and j['manifold'] and j['vertices']!=json.load(open('$WORK/tri.json'))['vertices'] and j['image_interpolation']=='nearest'" "nearest image: two labels, another mesh"
expect_exit 2 "bad interpolation" -- "$M" --image "$WORK/two.nrrd" --image-interpolation cubic --quiet
expect_stderr "image-interpolation" "bad interpolation is named"
expect_exit 2 "tessera-quality on a missing file" -- "$Q" "$WORK/none.mesh"

# Optimizers: the sequence raises the minimum dihedral angle, reports each pass, validates.
expect_exit 0 "odt,perturb,exude" -- "$M" --implicit sphere --facet-size 0.12 --facet-distance 0.012 --cell-size 0.12 --optimize exude,odt,perturb --validate --quiet --out "$WORK/opt.mesh" --stats-json "$WORK/opt.json"
json_check "$WORK/opt.json" "[p['name'] for p in j['optimize']]==['odt','perturb','exude'] and j['seconds_optimize']>0 and j['min_dihedral_deg']>j['min_dihedral_refined_deg'] and j['min_dihedral_deg']>=15 and j['max_dihedral_deg']<=165 and j['complex_valid'] and j['manifold'] and j['euler_characteristic']==2" "optimized sphere: passes in order, 15..165 degrees, valid"
expect_exit 0 "tessera-quality on the optimized mesh" -- "$Q" "$WORK/opt.mesh" --stats-json "$WORK/optq.json"
json_check "$WORK/optq.json" "j['inverted_cells']==0 and j['min_dihedral_deg']>=15" "optimized mesh read back"
expect_exit 2 "unknown optimizer" -- "$M" --implicit sphere --optimize odt,smooth --quiet
expect_stderr "smooth" "unknown optimizer is named"
expect_exit 2 "optimizer on a surface mesh" -- "$M" --implicit sphere --surface-only --optimize odt --quiet
expect_stderr "surface-only" "surface-only conflict is named"

# Bad-input campaign (helper-41), each fixture named after what it caught.
# Crash (SIGSEGV): subnormal coordinates made the AABB tree's bin index int(NaN).
python3 - "$WORK" <<'PY'
import sys
V=[(1,0,0),(-1,0,0),(0,1,0),(0,-1,0),(0,0,1),(0,0,-1)]
F=[(0,2,4),(2,1,4),(1,3,4),(3,0,4),(2,0,5),(1,2,5),(3,1,5),(0,3,5)]
for name, s in (("subnormal_octa_crash.off", 1e-310), ("huge_octa_nan_points.off", 1e300)):
    with open(sys.argv[1] + "/" + name, "w") as f:
        f.write("OFF\n6 8 0\n" + "".join("%r %r %r\n" % (x*s, y*s, z*s) for x, y, z in V) + "".join("3 %d %d %d\n" % t for t in F))
PY
expect_exit 2 "subnormal coordinates: refused, no crash" -- "$M" --surface "$WORK/subnormal_octa_crash.off" --facet-size 0.3 --quiet
expect_stderr "outside the supported scale" "subnormal domain message"
# Silently wrong (or 'point has a NaN coordinate'): coordinates whose squares overflow.
expect_exit 2 "huge coordinates: refused" -- "$M" --surface "$WORK/huge_octa_nan_points.off" --facet-size 1e299 --quiet
expect_stderr "outside the supported scale" "huge domain message"
# Hang (the time budget never reached): an octahedron of radius 1 at 1e15 (ulp 0.125), where every
# far point of the inside test's rays near a vertex was degenerate. Now it ends, with a status.
python3 - "$WORK" <<'PY'
import sys
c = 1e15
V = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
F = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
with open(sys.argv[1] + "/far_offset_ray_hang.off", "w") as f:
    f.write("OFF\n6 8 0\n" + "".join("%r %r %r\n" % (x + c, y + c, z + c) for x, y, z in V) + "".join("3 %d %d %d\n" % t for t in F))
PY
rc=0
timeout 60 "$M" --surface "$WORK/far_offset_ray_hang.off" --facet-size 0.1 --facet-distance 0.01 --quiet > /dev/null 2>&1 || rc=$?
if [ "$rc" -eq 124 ]; then echo "FAIL: far-offset octahedron: still hangs"; failures=$((failures + 1)); fi
# Two lines: without --facet-size the default derived from the domain was announced first.
expect_exit 2 "huge coordinates, default sizes: refused" -- "$M" --surface "$WORK/huge_octa_nan_points.off" --quiet
expect_stderr "outside the supported scale" "huge domain message, no default-size warning before it"
# Hang and memory bomb: a detached NRRD header naming a device was read until memory ran out.
printf 'NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\ndata file: /dev/zero\n' > "$WORK/devzero_hang.nhdr"
expect_exit 2 "NRRD data file /dev/zero" -- timeout 60 "$M" --image "$WORK/devzero_hang.nhdr" --quiet
expect_stderr "not a regular file" "device data file message"
# Silently ignored: --bounding-radius nan with a catalog surface.
expect_exit 2 "--bounding-radius nan with --implicit" -- "$M" --implicit sphere --bounding-radius nan --quiet
expect_stderr "bounding-radius" "bad bounding radius is named"
# Silently ignored: a directory as --label-cell-size-file; binary garbage was printed raw.
expect_exit 2 "--label-cell-size-file a directory" -- "$M" --image "$WORK/two.nrrd" --label-cell-size-file "$WORK" --quiet
printf '\001\002\000\033[2J\r\n' > "$WORK/garbage_sizes.txt"
expect_exit 2 "binary --label-cell-size-file" -- "$M" --image "$WORK/two.nrrd" --label-cell-size-file "$WORK/garbage_sizes.txt" --quiet
expect_stderr "garbage_sizes.txt:1: expected 'L S'.*got '.x01.x02.x00.x1b\[2J'" "binary size file: one printable line"
# Unclear: the oracle's checks did not name the --surface file.
expect_exit 2 "open surface names the file" -- "$M" --surface "$WORK/open.off" --quiet
expect_stderr "--surface .*open.off: surface: " "file named in the oracle's message"
# Silent exit 3: tessera-quality on an inverted mesh said nothing (with --quiet).
printf 'MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nTetrahedra\n1\n1 3 2 4 1\nEnd\n' > "$WORK/inverted_silent.mesh"
expect_exit 3 "tessera-quality: inverted cell" -- "$Q" "$WORK/inverted_silent.mesh" --quiet
expect_stderr "1 of 1 cells are inverted or flat" "inverted cells are reported"
expect_exit 2 "--seed beyond 2^64" -- "$M" --implicit sphere --seed 99999999999999999999 --quiet
expect_stderr "is out of range" "seed out of range message"
# Silently wrong: tessera-quality measured a tetrahedron at 1e308 (volume inf, min dihedral 180, exit 0).
printf 'MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1e308 0 0 0\n0 1e308 0 0\n0 0 1e308 0\nTetrahedra\n1\n1 2 3 4 1\nEnd\n' > "$WORK/huge_quality_inf.mesh"
expect_exit 2 "tessera-quality: coordinates beyond the double range" -- "$Q" "$WORK/huge_quality_inf.mesh" --quiet
expect_stderr "outside the supported scale" "quality scale message"
finish
