#!/usr/bin/env bash
# Re-splits the Warp pack (.gpu/site.part-NN, from ../shared/gpu/pack-warp.sh) into parts that each fit one device
# call beside the working tree that every call carries: 64 MiB in all (the device tool's limit), less the tracked
# and untracked-but-not-ignored files, less .gpu/kcache.tar.xz (which the first stage call carries with part 00),
# less a 1 MiB margin. Prints the stage calls to make. Run from anywhere in the checkout:
#   bash benchmarks/split_pack.sh
# (The tree grew from 26 MiB at 6d26396 to 45.1 MiB at 7a8552d; pack-warp.sh's two halves stopped fitting long ago.)
set -euo pipefail
root=$(git rev-parse --show-toplevel)
cd "$root"
ls .gpu/site.part-?? >/dev/null 2>&1 || { echo "split_pack.sh: no .gpu/site.part-NN: run bash ../shared/gpu/pack-warp.sh first" >&2; exit 2; }
limit=$((64 * 1024 * 1024))
tree=$( { git ls-files -z; git ls-files -z --others --exclude-standard; } | xargs -0 -r du -cb 2>/dev/null | awk 'END {print $1}')
kcache=0
[ ! -f .gpu/kcache.tar.xz ] || kcache=$(stat -c %s .gpu/kcache.tar.xz)
part=$((limit - tree - kcache - 1024 * 1024))
[ "$part" -gt 4000000 ] || { echo "split_pack.sh: the tree ($tree bytes) leaves no room for a pack part" >&2; exit 3; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat .gpu/site.part-?? > "$work/site.tar.xz"
xz -t "$work/site.tar.xz" || { echo "split_pack.sh: the parts do not make a whole pack" >&2; exit 3; }
rm -f .gpu/site.part-??
split -b "$part" -d -a 2 "$work/site.tar.xz" .gpu/site.part-
parts=(.gpu/site.part-??)
last=${parts[-1]}
echo "tree $tree bytes, kcache $kcache bytes: ${#parts[@]} parts of at most $part bytes"
for p in "${parts[@]}"; do
  extra=""
  [ "$p" != .gpu/site.part-00 ] || [ "$kcache" = 0 ] || extra=', ".gpu/kcache.tar.xz"'
  if [ "$p" = "$last" ]; then
    echo "  last: carry [\"$p\"] with the first call of any other phase"
  else
    echo "  stage: carry [\"$p\"$extra], bash benchmarks/gpu_session.sh stage"
  fi
done
