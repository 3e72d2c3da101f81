# shellcheck shell=bash
# Sourced by the reproduce_* and improvement_round.sh scripts. Set TIMED_TAG first: it prefixes the
# timing lines ("[TAG] label: N s").
# timed LABEL CMD ...: runs CMD, then prints how long it took.
timed() { local label=$1; shift; local t0=$SECONDS; "$@"; echo "[${TIMED_TAG:-run}] $label: $((SECONDS - t0)) s"; }
# is_wanted NAME [WANTED ...]: true when no names were asked for, or NAME is one of them (the scripts
# that run a list of named evaluations).
is_wanted() {
  local name=$1
  shift
  [ $# -eq 0 ] && return 0
  case " $* " in *" $name "*) return 0 ;; esac
  return 1
}
# plot_paired_rows TITLE OUT_PNG ROW ...: draws scripts/plot_paired.py's chart (in % of the base, with the
# issue's -15% goal) from "label|BASE_RUN:policy|OTHER_RUN:policy" rows, when there is a row and TRIALS (if
# set) leaves two trials for a paired SE.
plot_paired_rows() {
  local title=$1 out=$2
  shift 2
  if [ $# -gt 0 ] && [ "${TRIALS:-2}" -ge 2 ]; then
    /usr/bin/python3 scripts/plot_paired.py --percent --goal -15 --title "$title" --out "$out" "$@"
  fi
}
