#!/usr/bin/env bash
# One shape for the scenario → run → report stacks (README.md §Architecture): in campaign/, evaluation/ and
# experiments/, every <stack>_spec.h has a <stack>_run.h and a <stack>_report.h beside it, and each of the
# three starts with its stage ("// Stage N of the ... stack"). Prints the offenders; exit 1 if any.
set -u
cd "$1" || exit 2
bad=0
stacks=0
for spec in campaign/*_spec.h evaluation/*_spec.h experiments/*_spec.h; do
  [ -e "$spec" ] || continue
  stacks=$((stacks + 1))
  stem=${spec%_spec.h}
  n=1
  for stage in spec run report; do
    f="${stem}_${stage}.h"
    if [ ! -f "$f" ]; then
      echo "$spec: no $f (every stack has <stack>_spec.h, <stack>_run.h, <stack>_report.h)"
      bad=1
    elif ! head -n 1 "$f" | grep -q "^// Stage $n of the "; then
      echo "$f: the first line does not say its stage (\"// Stage $n of the <stack> stack ...\")"
      bad=1
    fi
    n=$((n + 1))
  done
done
if [ "$stacks" -lt 5 ]; then
  echo "expected at least 5 stacks (campaign, perception, verify, birth, experiment), found $stacks"
  bad=1
fi
[ $bad -eq 0 ] && echo "checked $stacks stacks: spec, run and report each, stage stated"
exit $bad
