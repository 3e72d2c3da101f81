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
