#!/usr/bin/env bash
# The performance head end to end: head-data killed with -9 and run again ends with the chunk
# files of an uninterrupted run, extends to more terrains, refuses another J or a damaged chunk;
# head-train is deterministic; export --head makes a schema-3 model that robogan ranks by
# predicted J, and refuses a head of another J. Refusals are one line with the right exit code.
set -u
T=${1:?usage: head_test.sh path/to/robogan-train path/to/robogan}
R=${2:?usage: head_test.sh path/to/robogan-train path/to/robogan}
dir=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$dir"' EXIT
source "$(dirname "$0")/check_lib.sh"
small=(--chunk-terrains 2 --designs-per-terrain 6 --duration 3)

for sub in head-data head-train; do check "help-$sub" 0 "" -- "$T" "$sub" --help; done
check no-out 2 "--out" -- "$T" head-data --terrains 2
check bad-designs 2 "--designs-per-terrain" -- "$T" head-data --out "$dir/x" --designs-per-terrain 0

check data-a 0 "" -- "$T" head-data --out "$dir/a" --terrains 6 --threads 2 --json "${small[@]}"
grep -q '"chunks_complete":3' "$dir/out" && ok || bad "data-a: $(cat "$dir/out")"
[ "$(ls "$dir/a" | wc -l)" -eq 3 ] && ok || bad "data-a: $(ls "$dir/a")"
# Killed mid-run, then run again: the same files.
"$T" head-data --out "$dir/b" --terrains 6 --threads 2 "${small[@]}" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 400); do [ -f "$dir/b/head-samples-00000.csv" ] && break; sleep 0.05; done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
ls "$dir/b" | grep -vq '^head-samples-0000[0-2].csv$' && bad "kill -9 left a partial file: $(ls "$dir/b")" || ok
killed_at=$(ls "$dir/b" | grep -c '^head-samples-0000[0-2].csv$')
[ "$killed_at" -ge 1 ] && [ "$killed_at" -lt 3 ] && ok || bad "kill -9 did not land mid-run ($killed_at of 3 chunks)"
# SIGINT between chunks: exit 1 with one line saying how to continue, never a finished-looking 0.
"$T" head-data --out "$dir/i" --terrains 16 --threads 2 "${small[@]}" >/dev/null 2>"$dir/i.err" &
pid=$!
for _ in $(seq 400); do [ -f "$dir/i/head-samples-00000.csv" ] && break; sleep 0.05; done
kill -INT $pid; wait $pid; rc=$?
if [ "$(ls "$dir/i" | wc -l)" -lt 8 ]; then
  [ "$rc" -eq 1 ] && [ "$(wc -l <"$dir/i.err")" -eq 1 ] && grep -q "interrupted with [1-7] of 8 chunks in $dir/i; run the same command again to continue" "$dir/i.err" && ok ||
    { bad "SIGINT: exit $rc, want 1 and one line"; cat "$dir/i.err"; }
else
  bad "SIGINT did not land mid-run: $(ls "$dir/i")"
fi
check data-b 0 "" -- "$T" head-data --out "$dir/b" --terrains 6 --threads 1 "${small[@]}"
diff -r -x .lock "$dir/a" "$dir/b" >/dev/null && ok || bad "resumed head-data differs from the uninterrupted run"
printf x >"$dir/b/head-samples-00099.csv.tmp.AbC123"; printf x >"$dir/b/notes.txt.tmp.AbC123"  # a killed run's chunk; not ours
check extend 0 "" -- "$T" head-data --out "$dir/b" --terrains 8 --json "${small[@]}"
[ ! -e "$dir/b/head-samples-00099.csv.tmp.AbC123" ] && [ -e "$dir/b/notes.txt.tmp.AbC123" ] && ok || bad "head-data and temporaries: $(ls "$dir/b")"
grep -q '"chunks_written":1' "$dir/out" && ok || bad "extend: $(cat "$dir/out")"
check other-j 1 "holds J of" -- "$T" head-data --out "$dir/a" --terrains 6 --chunk-terrains 2 --designs-per-terrain 6 --duration 4
check other-spec 1 "was made with --seed 1 --chunk-terrains 2 --designs-per-terrain 6, not --seed 1 --chunk-terrains 2 --designs-per-terrain 5" -- "$T" head-data --out "$dir/a" --terrains 6 --chunk-terrains 2 --designs-per-terrain 5 --duration 3
cp -r "$dir/a" "$dir/damaged"
head -c 200 "$dir/a/head-samples-00001.csv" >"$dir/damaged/head-samples-00001.csv"
check damaged-chunk 1 "head-samples-00001.csv" -- "$T" head-data --out "$dir/damaged" --terrains 6 "${small[@]}"
check train-damaged 1 "head-samples-00001.csv" -- "$T" head-train --data "$dir/damaged" --out "$dir/h.bin"
check train-out-nowhere 1 "--out $dir/none/h.bin: cannot write there" -- "$T" head-train --data "$dir/a" --out "$dir/none/h.bin"

# head-train: deterministic, figures in --json.
hs=(--steps 30 --hidden 16 --feature-dim 4 --channels 2 --terrains-per-batch 2)
check head-train 0 "" -- "$T" head-train --data "$dir/a" --out "$dir/h1.bin" --json "${hs[@]}" --validation-fraction 0.3
grep -q '"validation_spearman"' "$dir/out" && grep -q '"samples":36' "$dir/out" && ok || bad "head-train: $(cat "$dir/out")"
check head-train-again 0 "" -- "$T" head-train --data "$dir/a" --out "$dir/h2.bin" "${hs[@]}" --validation-fraction 0.3
cmp -s "$dir/h1.bin" "$dir/h2.bin" && ok || bad "head-train is not deterministic"
check no-data 1 "x-empty" -- "$T" head-train --data "$dir/x-empty" --out "$dir/h.bin"
mkdir -p "$dir/empty"
check empty-data 1 "no head-samples" -- "$T" head-train --data "$dir/empty" --out "$dir/h.bin"
# A sample that is not a J, or a chunk copied under another number, is refused, not learned from.
cp -r "$dir/a" "$dir/nan"
awk -F, -v OFS=, 'NR == 5 { $3 = "nan" } { print }' "$dir/a/head-samples-00001.csv" >"$dir/nan/head-samples-00001.csv"
check train-nan-sample 1 "head-samples-00001.csv:5: j_m is not a J in metres" -- "$T" head-train --data "$dir/nan" --out "$dir/h.bin" "${hs[@]}"
check data-nan-sample 1 "head-samples-00001.csv:5: j_m is not a J in metres" -- "$T" head-data --out "$dir/nan" --terrains 6 "${small[@]}"
cp -r "$dir/a" "$dir/seed"
awk -F, -v OFS=, 'NR == 5 { $1 = "999999999999999999999999" } { print }' "$dir/a/head-samples-00001.csv" >"$dir/seed/head-samples-00001.csv"
check train-foreign-seed 1 "head-samples-00001.csv:5: terrain_seed 999999999999999999999999 is not terrain 0 of this chunk" -- "$T" head-train --data "$dir/seed" --out "$dir/h.bin" "${hs[@]}"
cp -r "$dir/a" "$dir/copied"
cp "$dir/a/head-samples-00000.csv" "$dir/copied/head-samples-00007.csv"
check train-copied-chunk 1 "head-samples-00007.csv holds chunk 0" -- "$T" head-train --data "$dir/copied" --out "$dir/h.bin" "${hs[@]}"
# head-data too: a copied chunk is not taken for the one its name says (it had counted it done).
cp -r "$dir/a" "$dir/copied2" && cp "$dir/a/head-samples-00000.csv" "$dir/copied2/head-samples-00001.csv"
check data-copied-chunk 1 "head-samples-00001.csv holds chunk 0, not 1" -- "$T" head-data --out "$dir/copied2" --terrains 6 "${small[@]}"
# A header of no terrains or designs is refused by line (it let rows of any seed through).
mkdir -p "$dir/counts"
printf '%s\n# head samples: seed 1, chunk 0, terrains -1, designs -1\nterrain_seed,design,j_m\n5,wwwwww,3.0\n' \
  "$(head -1 "$dir/a/head-samples-00000.csv")" >"$dir/counts/head-samples-00000.csv"
check train-bad-counts 1 "head-samples-00000.csv:2: chunk, terrains and designs must be" -- "$T" head-train --data "$dir/counts" --out "$dir/h.bin" "${hs[@]}"
# Chunks of two head-data runs (another --seed) in one directory are refused, not trained on as one.
check data-seed2 0 "" -- "$T" head-data --out "$dir/s2" --terrains 8 --seed 2 "${small[@]}"
cp -r "$dir/a" "$dir/mixed" && cp "$dir/s2/head-samples-00003.csv" "$dir/mixed/"
check train-mixed-runs 1 "head-samples-00003.csv was made with --seed 2" -- "$T" head-train --data "$dir/mixed" --out "$dir/h.bin" "${hs[@]}"
# One head-data at a time in a directory: a second one is refused and writes no chunk.
hold_lock "$dir/locked"
check data-locked 1 "$dir/locked is in use by another" -- "$T" head-data --out "$dir/locked" --terrains 2 "${small[@]}"
[ -z "$(ls "$dir/locked")" ] && ok || bad "a refused head-data wrote $(ls "$dir/locked")"
kill $holder; wait $holder 2>/dev/null
# Too few terrains to hold any out: no held-out figures, rather than zeros.
check head-train-none-held-out 0 "" -- "$T" head-train --data "$dir/a" --out "$dir/h0.bin" --json "${hs[@]}" --validation-fraction 0.01
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["validation_terrains"] == 0 and d["validation_rmse_m"] is None and d["validation_spearman"] is None, d' "$dir/out" &&
  ok || bad "no held-out terrains: $(cat "$dir/out")"

# export --head: a tiny run of the same J (3-s episodes), then the model ranks by predicted J.
cat >"$dir/tiny.json" <<'JSON'
{"preset": "quick", "iterations": 2, "terrains_per_iteration": 2, "designs_per_terrain": 4,
 "bgan_samples": 2, "feature_dim": 8, "hidden": 16, "duration_s": 3, "episodes": 2, "checkpoint_every": 2}
JSON
check run 0 "" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/run" --threads 2
check export-head 0 "" -- "$T" export --run-dir "$dir/run" --head "$dir/h1.bin" --out "$dir/m.rgm" --json
check export-bad-prior 2 "--head-prior-weight" -- "$T" export --run-dir "$dir/run" --head "$dir/h1.bin" --head-prior-weight -1 --out "$dir/p.rgm"
check export-plain 0 "" -- "$T" export --run-dir "$dir/run" --out "$dir/plain.rgm"
check export-prior-without-head 2 "--head-prior-weight requires --head" -- "$T" export --run-dir "$dir/run" --head-prior-weight 0.1 --out "$dir/p.rgm"
check export-model-best 2 "excludes" -- "$T" export --model "$dir/m.rgm" --best --out "$dir/p.rgm"
check info 0 "" -- "$R" model info --json "$dir/m.rgm"
grep -q '"schema_version":3' "$dir/out" && grep -q '"performance_head":{' "$dir/out" && grep -q '"prior_weight_m":0.3' "$dir/out" && ok || bad "info: $(cat "$dir/out")"
check design-head 0 "" -- "$R" design --model "$dir/m.rgm" --terrain-seed 1001 --max wheel=0 --count 4 --json
python3 - "$dir/out" <<'PY' && ok || bad "design-head: $(cat "$dir/out")"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["ranking"] == "predicted_j", d["ranking"]
js = [x["predicted_j_m"] for x in d["designs"]]
assert len(js) == 4 and js == sorted(js, reverse=True), js
assert all("w" not in x["design"] for x in d["designs"])
PY
check design-probability 0 "" -- "$R" design --model "$dir/m.rgm" --terrain-seed 1001 --rank probability --json
grep -q '"ranking":"probability"' "$dir/out" && grep -q '"predicted_j_m":null' "$dir/out" && ok || bad "design --rank probability"
check design-no-head 2 "no performance head" -- "$R" design --model "$dir/plain.rgm" --terrain-seed 1001 --rank predicted
check design-bad-rank 2 "--rank" -- "$R" design --model "$dir/m.rgm" --terrain-seed 1001 --rank best
# export --model: the generator of a model file with another (or a first) head; re-exporting the
# run's model with the same head gives the same bytes.
check export-model 0 "" -- "$T" export --model "$dir/m.rgm" --head "$dir/h1.bin" --out "$dir/m2.rgm"
cmp -s "$dir/m.rgm" "$dir/m2.rgm" && ok || bad "export --model with the same head changed the model"
check export-model-plain 0 "" -- "$T" export --model "$dir/plain.rgm" --head "$dir/h1.bin" --out "$dir/m3.rgm"
cmp -s "$dir/m.rgm" "$dir/m3.rgm" && ok || bad "export --model added a head unlike export --run-dir --head"
check export-model-no-head 2 "--head FILE is required" -- "$T" export --model "$dir/m.rgm" --out "$dir/x.rgm"
check export-both 2 "excludes" -- "$T" export --model "$dir/m.rgm" --run-dir "$dir/run" --head "$dir/h1.bin" --out "$dir/x.rgm"
check export-neither 2 "--run-dir DIR or --model FILE" -- "$T" export --out "$dir/x.rgm"
check export-model-garbage 1 "tiny.json" -- "$T" export --model "$dir/tiny.json" --head "$dir/h1.bin" --out "$dir/x.rgm"
check export-garbage 1 "not a performance head file" -- "$T" export --run-dir "$dir/run" --head "$dir/tiny.json" --out "$dir/g.rgm"
# A head trained on another J (4-s episodes) is refused.
check data-4s 0 "" -- "$T" head-data --out "$dir/c" --terrains 2 --chunk-terrains 2 --designs-per-terrain 6 --duration 4
check head-4s 0 "" -- "$T" head-train --data "$dir/c" --out "$dir/h4.bin" "${hs[@]}" --validation-fraction 0
check export-other-j 1 "predicts J of" -- "$T" export --run-dir "$dir/run" --head "$dir/h4.bin" --out "$dir/o.rgm"
[ ! -e "$dir/o.rgm" ] && [ ! -e "$dir/g.rgm" ] && ok || bad "a refused export wrote a model file"

echo "head_cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
