#!/usr/bin/env bash
# MeshLab's Iso-parametrization + Iso-parametrization Remeshing on one mesh,
# through meshlabserver (MeshLab 2020.09, Debian's `meshlab` package) under
# Xvfb, for the comparison in docs/remesh.md.
#
#   scripts/iso_compare.sh INPUT OUTPUT.ply [SAMPLING_RATE [TIMEOUT_S]]
#
# Prints one line: `<input> ok|failed|timeout <seconds> <faces>`. The remesh's
# distances to the input are then measured with vtile's own measure
# (vtile::param::measure::mesh_distances), as vtile's remesh is.
# MeshLab 2020.09 aborts a script that leaves out a parameter: all are given.
set -u
in=$1
out=$2
rate=${3:-10}
limit=${4:-300}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/iso.mlx" <<MLX
<!DOCTYPE FilterScript>
<FilterScript>
 <filter name="Iso Parametrization: Main">
  <Param type="RichInt" value="100" name="targetAbstractMinFaceNum"/>
  <Param type="RichInt" value="200" name="targetAbstractMaxFaceNum"/>
  <Param type="RichEnum" value="0" name="stopCriteria" enum_val0="Best Heuristic" enum_val1="Area + Angle" enum_val2="Regularity" enum_val3="L2" enum_cardinality="4"/>
  <Param type="RichInt" value="1" name="convergenceSpeed"/>
  <Param type="RichBool" value="true" name="DoubleStep"/>
  <Param type="RichString" value="" name="AbsLoadName"/>
  <Param type="RichString" value="" name="AbsSaveName"/>
 </filter>
 <filter name="Iso Parametrization Remeshing">
  <Param type="RichInt" value="$rate" name="SamplingRate"/>
 </filter>
</FilterScript>
MLX
start=$(date +%s.%N)
timeout "$limit" xvfb-run -a meshlabserver -i "$in" -o "$out" -s "$dir/iso.mlx" > "$dir/log.txt" 2>&1
rc=$?
end=$(date +%s.%N)
secs=$(echo "$end - $start" | bc)
if [ "$rc" = 124 ]; then
    status=timeout
elif [ "$rc" = 0 ] && [ -s "$out" ]; then
    status=ok
else
    status=failed
    grep -m1 -iE "non possible|failed|error" "$dir/log.txt" >&2 || true
fi
faces=$(grep -a -m1 "^element face" "$out" 2>/dev/null | awk '{print $3}')
echo "$(basename "$in") $status $secs ${faces:-0}"
