#!/bin/sh
# Runs a command on a file system that fills up: full_disk.sh KB DIR CMD [ARG...]
# DIR's files are copied onto a fresh tmpfs of their size plus KB kibibytes, mounted over DIR in a
# private mount namespace (unshare -Urm: no root needed where user namespaces are allowed); CMD runs
# in DIR; what it left there is copied back into DIR. The exit status is CMD's. Where no namespace
# can be made, CMD runs in DIR under `ulimit -f` (each file limited to the same size, EFBIG
# instead of ENOSPC), and "full_disk.sh: ulimit" is printed to stderr.
set -u
kb=$1
dir=$(cd "$2" && pwd)
shift 2
before=$(mktemp -d) after=$(mktemp -d)
cp -a "$dir"/. "$before"/
size=$(( $(du -sk "$before" | cut -f1) + kb ))
if unshare -Urm true 2>/dev/null; then
  unshare -Urm sh -c '
    mount -t tmpfs -o size="$1"k cdas_full_disk "$2" || exit 125
    cp -a "$3"/. "$2"/ && cd "$2" || exit 125
    shift 4
    "$@"
    rc=$?
    cp -a . "$0"/
    exit $rc' "$after" "$size" "$dir" "$before" x "$@"
  rc=$?
  find "$dir" -mindepth 1 -delete
  cp -a "$after"/. "$dir"/
else
  echo "full_disk.sh: ulimit" >&2
  (cd "$dir" && trap '' XFSZ && ulimit -f "$size" && exec "$@")
  rc=$?
fi
chmod --reference="$before" "$dir"
rm -rf "$before" "$after"
exit $rc
