#!/bin/bash
# The bash completion (scripts/bash-completion/crossdyn) without and, when
# Debian's bash-completion package is installed, with _init_completion:
# the COMPREPLY of a command line as bash would split it (COMP_WORDBREAKS
# with '=', the default, and without).
#
# usage: test_completion.sh COMPLETION_SCRIPT CROSSDYN WORKDIR
set -u
script=$(realpath "$1") xd=$(realpath "$2") work=$3
PATH=$(dirname "$xd"):$PATH   # the lines name the program as crossdyn
COMP_WORDBREAKS=$' \t\n"\'><=;|&(:'   # bash's default
rm -rf "$work" && mkdir -p "$work/sub" && cd "$work" || exit 1
touch a.ini a.h5 b.ini c.txt camp.h5 rec.csv
fails=0

# comp LINE: COMP_LINE, COMP_POINT and COMP_WORDS/COMP_CWORD split as bash
# splits them (at blanks, and '=' a word of its own when it is a break),
# then _crossdyn; the replies in REPLY_TEXT, sorted, one line.
comp() {
  COMP_LINE=$1 COMP_POINT=${#1}
  local w words=()
  read -r -a ws <<< "$1"
  [[ $1 == *' ' ]] && ws+=("")
  for w in "${ws[@]}"; do
    if [[ $COMP_WORDBREAKS == *=* && $w == *=* ]]; then
      while [[ $w == *=* ]]; do
        [[ -n ${w%%=*} ]] && words+=("${w%%=*}")
        words+=("=")
        w=${w#*=}
      done
      words+=("$w")
    else
      words+=("$w")
    fi
  done
  COMP_WORDS=("${words[@]}") COMP_CWORD=$((${#words[@]} - 1))
  COMPREPLY=()
  _crossdyn crossdyn "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD-1]}"
  REPLY_TEXT=$(printf '%s\n' "${COMPREPLY[@]}" | sort | tr '\n' ' ')
  REPLY_TEXT=${REPLY_TEXT% }
}

expect() { # LINE WANT: the sorted replies, blank-separated
  comp "$1"
  if [[ $REPLY_TEXT == "$2" ]]; then
    echo "ok    [$mode] '$1' -> '$REPLY_TEXT'"
  else
    echo "FAIL  [$mode] '$1' -> '$REPLY_TEXT', expected '$2'"
    fails=$((fails + 1))
  fi
}

cases() {
  # bash replaces the text after the last '=': the reply is that part only
  expect "crossdyn run --set solver.method=i" "ida"
  expect "crossdyn run --set=solver.method=c" "cvode"
  expect "crossdyn run --set solver.cont" "solver.contact="
  expect "crossdyn run --set=solver.me" "solver.method="
  expect "crossdyn pre" "predict"
  expect "crossdyn predict --l" "--limit"
  expect "crossdyn run --st" "--stats"
  expect "crossdyn check --q" "--quiet"
  expect "crossdyn calibrate a.ini camp.h5 --fit settlement.plastic_c" \
    "settlement.plastic_constant"
  expect "crossdyn calibrate a.ini camp.h5 --fit settlement.plastic_constant,settlement.viscop" \
    "settlement.plastic_constant,settlement.viscoplastic_constant"
  expect "crossdyn calibrate a.ini camp.h5 --fit=settlement.plastic_c" \
    "settlement.plastic_constant"
  # a CASE is a *.ini (or a directory to go on into)
  expect "crossdyn run " "a.ini b.ini sub/"
  expect "crossdyn check a" "a.ini"
  expect "crossdyn sweep " "a.ini b.ini sub/"
  expect "crossdyn case " "a.h5 camp.h5 sub/"
  expect "crossdyn trajectory " "a.h5 camp.h5 rec.csv sub/"
  expect "crossdyn run --restart a" "a.h5"
}

source "$script"
mode="plain, '=' breaks"
cases
saved=$COMP_WORDBREAKS
COMP_WORDBREAKS=${COMP_WORDBREAKS//=/}
mode="plain, no '=' break"
expect "crossdyn run --set solver.method=i" "solver.method=ida"
expect "crossdyn run --set=solver.method=i" "--set=solver.method=ida"
COMP_WORDBREAKS=$saved

bc=/usr/share/bash-completion/bash_completion
if [[ -r $bc ]]; then
  # shellcheck disable=SC1090
  source "$bc"
  source "$script"
  mode="bash-completion"
  cases
else
  echo "note: $bc not installed (Debian package bash-completion):" \
       "the _init_completion path is not checked"
fi
echo "$fails failed"
((fails == 0))
