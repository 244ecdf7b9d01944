#!/bin/sh
# usage: run.sh REDMILL OUT_DIR
# The measuring loop of docs/posture-map.md: 8 maximin postures, then two rounds of 6 postures
# chosen by variance (campaign design --map --job), each round simulated on the synthetic cell
# (every posture so far), processed, mapped (GP) and planned. design_N.json is round N's design
# summary (its decision_sd_before is the decision sd of the map of rounds 0..N-1).
set -eu
here=$(dirname "$0")
data="$here/../../datasets/paper_cell"
out="$2"
"$1" campaign design --robot "$data/robot.toml" --path "$data/slots.csv" --job "$here/job.toml" \
  --budget 8 --out "$out/postures_0.csv" > "$out/design_0.json"
postures="--postures $out/postures_0.csv"
round=0
while :; do
  # shellcheck disable=SC2086 # one --postures per round's file
  "$1" campaign generate $postures --out "$out/campaign_$round.h5" > /dev/null
  "$1" campaign process "$out/campaign_$round.h5" --out "$out/processed_$round.h5" > /dev/null
  "$1" map build --campaign "$out/processed_$round.h5" --method gp --out "$out/map_$round.h5" \
    > /dev/null
  "$1" optimize --job "$here/job.toml" --map "$out/map_$round.h5" --out "$out/plan_$round" \
    --no-plots > /dev/null
  [ "$round" -lt 2 ] || break
  next=$((round + 1))
  "$1" campaign design --robot "$data/robot.toml" --path "$data/slots.csv" --job "$here/job.toml" \
    --map "$out/map_$round.h5" --budget 6 --out "$out/postures_$next.csv" > "$out/design_$next.json"
  postures="$postures --postures $out/postures_$next.csv"
  round=$next
done
# The last map's decision sd (a zero-budget design is an error, so one more pick is asked for).
"$1" campaign design --robot "$data/robot.toml" --path "$data/slots.csv" --job "$here/job.toml" \
  --map "$out/map_2.h5" --budget 1 --out "$out/postures_3.csv" > "$out/design_3.json"
