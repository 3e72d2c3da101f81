#!/bin/bash
# Runs a command on a file system that fills up: full_disk.sh KB DIR CMD [ARG...]
# DIR's files are copied onto a fresh tmpfs of their size plus KB kibibytes, mounted over DIR in a
# private mount namespace (unshare -Urm: no root needed where user namespaces are allowed); CMD runs
# in DIR; what it left there is copied back into DIR. The exit status is CMD's. Where no namespace
# can be made (or CDAS_FULL_DISK=ulimit), CMD runs in DIR under `ulimit -f KB`: each file it writes
# is limited to KB kibibytes (EFBIG instead of ENOSPC), and "full_disk.sh: ulimit" goes to stderr.
set -u
kb=$1
dir=$(cd "$2" && pwd)
shift 2
before=$(mktemp -d) after=$(mktemp -d)
cp -a "$dir"/. "$before"/
size=$(( $(du -sk "$before" | cut -f1) + kb ))
if [ "${CDAS_FULL_DISK:-}" != ulimit ] && unshare -Urm sh -c 'mount -t tmpfs -o size=64k cdas_probe "$0"' "$after" 2>/dev/null; then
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
  (cd "$dir" && trap '' XFSZ && ulimit -f "$kb" && exec "$@")
  rc=$?
fi
chmod --reference="$before" "$dir"
rm -rf "$before" "$after"
exit $rc
