#!/usr/bin/env bash
# Writes the seed corpora of tests/fuzz/corpus/ (checked in; run again only to remake them):
# small files from the virtual rig, hem frf and the presets, and the attack cases of issue 15.
# Needs the release build (build/release/hem).
set -euo pipefail
cd "$(dirname "$0")/../.."
hem=build/release/hem
out=tests/fuzz/corpus
rm -rf "$out"
mkdir -p "$out"/{fuzz_timeseries_csv,fuzz_frf_csv,fuzz_either_csv,fuzz_params_json}
mkdir -p "$out"/{fuzz_http_request,fuzz_csv_upload,fuzz_request_head}
ts=$out/fuzz_timeseries_csv frf=$out/fuzz_frf_csv json=$out/fuzz_params_json http=$out/fuzz_http_request

# The first DWELLS dwells of a hem-timeseries file, each cut to its first ROWS rows (a seed
# must be small; the periods left still exceed the two a dwell needs).
trim_timeseries() {  # DWELLS ROWS < full.csv
  awk -F, -v dwells="$1" -v rows="$2" '
    /^#/ || !header { print; if (!/^#/) header = 1; next }
    { key = $1 "," $2; if (key != last) { n++; kept = 0; last = key } }
    n <= dwells && kept++ < rows { print }'
}

"$hem" presets sample1 >/tmp/hem-seed-sample1.json
"$hem" presets orifice-144 >/tmp/hem-seed-orifice.json
"$hem" rig --params /tmp/hem-seed-sample1.json --protocol case2 --seed 1 >/tmp/hem-seed-case2.csv
"$hem" rig --params /tmp/hem-seed-orifice.json --protocol case1 --seed 2 >/tmp/hem-seed-case1.csv
trim_timeseries 2 80 </tmp/hem-seed-case2.csv >"$ts/rig_case2_seed1.csv"
trim_timeseries 3 72 </tmp/hem-seed-case1.csv >"$ts/rig_case1_seed2.csv"
sed 's/$/\r/' "$ts/rig_case2_seed1.csv" >"$ts/crlf.csv"
# Attack cases: a latin-1 operator name, a row cut in the middle, 1e400, a blank amplitude,
# a header of 2000 columns, a last dwell of partial periods.
{ head -2 "$ts/rig_case2_seed1.csv"; printf '# operator: J\xe4ger\n'; tail -n +3 "$ts/rig_case2_seed1.csv"; } \
  >"$ts/latin1_comment.csv"
head -c -20 "$ts/rig_case2_seed1.csv" >"$ts/cut_mid_row.csv"
awk -F, -v OFS=, 'NR == 12 { $5 = "1e400" } { print }' "$ts/rig_case2_seed1.csv" >"$ts/1e400.csv"
awk -F, -v OFS=, 'NR == 12 { $1 = " " } { print }' "$ts/rig_case2_seed1.csv" >"$ts/blank_amplitude.csv"
{ printf 'amplitude_mm,frequency_hz,time_s,displacement_mm,force_n'
  for i in $(seq 1 2000); do printf ',c%d' "$i"; done; printf '\n'; } >"$ts/many_columns.csv"
head -n -5 "$ts/rig_case1_seed2.csv" >"$ts/partial_periods.csv"

"$hem" frf /tmp/hem-seed-case2.csv 2>/dev/null | head -12 >"$frf/hem_frf_case2.csv"
"$hem" frf /tmp/hem-seed-case1.csv 2>/dev/null | head -8 >"$frf/hem_frf_case1.csv"
# The polar form: amplitude, frequency, modulus and loss angle of the same points.
awk -F, -v OFS=, '/^#/ { print; next } { print $1, $2, $5, $6 }' "$frf/hem_frf_case1.csv" \
  >"$frf/polar.csv"
{ head -2 "$frf/hem_frf_case2.csv"; printf '# operator: M\xfcller\n'; tail -n +3 "$frf/hem_frf_case2.csv"; } \
  >"$frf/latin1_comment.csv"
head -c -15 "$frf/hem_frf_case2.csv" >"$frf/cut_mid_row.csv"
awk -F, -v OFS=, 'NR == 5 { $3 = "1e400" } { print }' "$frf/hem_frf_case2.csv" >"$frf/1e400.csv"
awk -F, -v OFS=, 'NR == 5 { $1 = "\t" } { print }' "$frf/hem_frf_case2.csv" >"$frf/blank_amplitude.csv"
cp "$ts/many_columns.csv" "$frf/many_columns.csv"
sed -i '1s/time_s,displacement_mm,force_n/k_n_per_mm,k2_n_per_mm,n_periods/' "$frf/many_columns.csv"

cp "$ts"/{rig_case2_seed1,latin1_comment,cut_mid_row,1e400}.csv "$out/fuzz_either_csv/"
cp "$frf"/{hem_frf_case2,polar}.csv "$out/fuzz_either_csv/"
cp "$ts"/{rig_case1_seed2,latin1_comment,cut_mid_row,blank_amplitude,many_columns}.csv \
  "$out/fuzz_csv_upload/"
cp "$frf"/{hem_frf_case1,polar,1e400}.csv "$out/fuzz_csv_upload/"

for preset in $("$hem" presets | awk 'NR > 1 {print $1}'); do
  "$hem" presets "$preset" >"$json/preset_$preset.json" 2>/dev/null || rm -f "$json/preset_$preset.json"
done
printf '{"format": "hem-params v1", "kr_n_per_m": 1e400}' >"$json/1e400.json"
printf '{"format": "hem-params v1", "notes": "J\xe4ger"}' >"$json/latin1_string.json"
printf '{"kr_n_per_m": 2e5, "effects": {"drive_point_mass": {"mr_kg": 0.03}}}' >"$json/effects.json"
python3 -c 'print("[" * 100 + "]" * 100, end="")' >"$json/nested_100.json"
python3 -c 'print("{\"a\":" * 70 + "1" + "}" * 70, end="")' >"$json/nested_objects_70.json"

# REST requests in the target's relaxed form (fuzz_http_request.cpp): request line, headers,
# an empty line, the body.
request() {  # NAME "METHOD TARGET" [CONTENT_TYPE BODY]
  if (($# > 2)); then
    printf '%s\nContent-Type: %s\n\n%s' "$2" "$3" "$4" >"$http/$1"
  else
    printf '%s\n\n' "$2" >"$http/$1"
  fi
}
request health "GET /api/health"
request presets "GET /api/presets"
request openapi "GET /api/openapi.json"
request samples "GET /api/samples"
request index "GET /"
request create_sample "POST /api/samples" application/json '{"name": "S1", "kind": "inertia_track", "notes": "n"}'
request patch_sample "PATCH /api/samples/1" application/json '{"notes": "changed", "li_m": 0.2}'
request delete_sample "DELETE /api/samples/1"
request sample_frf "GET /api/samples/1/frf"
request fixed_points "GET /api/samples/1/fixed-points"
request plot_svg "GET /api/samples/1/plots/K.svg"
request plot_json "GET /api/samples/1/plots/k2.json?log_x=1"
request run "GET /api/runs/1?signals=1"
request simulate "POST /api/simulate" application/json \
  "{\"params\": $(tr -d '\n' </tmp/hem-seed-sample1.json), \"amplitudes_mm\": [0.5], \"freq_hz\": \"5:15:5\"}"
request simulate_preset "POST /api/simulate" application/json \
  '{"preset": "sample1", "amplitudes_mm": [1], "freq_hz": "10:10:1"}'
request rig_custom "POST /api/rig" application/json \
  '{"preset": "sample1", "protocol": "custom", "amplitudes_mm": [1], "freq_hz": "10:10:1"}'
request upload "POST /api/samples/1/runs?file_name=a.csv&protocol=case1" text/csv \
  "$(cat "$frf/hem_frf_case1.csv")"
request identify "POST /api/samples/1/identify" application/json '{}'
request diagnose "POST /api/samples/1/diagnose" application/json '{}'
request job "GET /api/jobs/abc123"
# The server findings of issue 15: invalid UTF-8 in a path, an overlong '.', JSON nested deeply
# or not UTF-8, 1e400 in a body.
request path_ff "GET /api/x%FF"
request path_overlong_dot "GET /%c0%ae"
request query_ff "GET /api/samples/1/plots/K.svg?log_x=%FF"
request json_latin1 "POST /api/samples" application/json "$(printf '{"name": "J\xe4ger"}')"
request json_nested "POST /api/samples" application/json \
  "$(python3 -c 'print("[" * 5000 + "]" * 5000, end="")')"
request json_1e400 "POST /api/simulate" application/json '{"preset": "sample1", "amplitudes_mm": [1e400]}'
# Found by fuzz_http_request: valid UTF-8 where JSON wants a value (the parser quotes the
# first byte of 'ä' alone), and a file name that is not UTF-8 (the run is stored, then 500).
request json_bare_umlaut "POST /api/samples" application/json "$(printf '{"name": \xc3\xa4}')"
request upload_file_name_ff "POST /api/samples/1/runs?file_name=a%FF.csv" text/csv \
  "$(cat "$frf/hem_frf_case1.csv")"
# Heads as sent (fuzz_request_head.cpp): the framing attacks of issue 29 and heads that pass.
head=$out/fuzz_request_head
printf 'GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n' >"$head/get_health"
printf 'POST /api/samples HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: 13\r\nAuthorization: Bearer t%%41k' >"$head/post_token"
printf 'GET /api/health HTTP/1.1\r\nContent-Length: 48\r\n\r\nDELETE /api/samples/1 HTTP/1.1\r\nHost: x' >"$head/get_with_body"
printf 'BREW /api/health HTTP/1.1\r\nDELETE /api/samples/1 HTTP/1.1\r\nHost: x' >"$head/bad_line_then_request"
printf 'POST /api/samples HTTP/1.1\r\nContent-Length: %%35%%36' >"$head/content_length_percent"
printf 'GET / HTTP/1.1\r\nX: a\r\n folded' >"$head/folded_header"
printf 'GET /index.html HTTP/1.1\r\nRange: bytes=0-9' >"$head/range_one"
printf 'GET /index.html HTTP/1.1\r\nRange: bytes=0-99, 500-599,-20' >"$head/range_three"
printf 'GET /api/runs/1?signals=1 HTTP/1.1\r\nRange: bytes=0-%s' "$(printf ',0-%.0s' {1..999})" >"$head/range_1000"
printf 'bytes=5-,-5,0-0' >"$head/range_value_only"
printf 'GET / HTTP/1.1\nHost: x\n' >"$head/bare_lf"
# Rig exports (fuzz_rig_import.cpp): the styles of tests/data/rig-exports, cut small, and a bad
# one (1e400, a quote not closed).
rig=$out/fuzz_rig_import exports=tests/data/rig-exports
mkdir -p "$rig"
cp "$exports/lms-testlab-frf.csv" "$rig/lms_testlab_frf.csv"
head -60 "$exports/mts-testsuite-dwell-1.csv" >"$rig/mts_dwell_cut.csv"
head -80 "$exports/instron-wavematrix-test.csv" >"$rig/wavematrix_cut.csv"
printf 'Frequency [Hz];Amplitude [mm];Dynamic stiffness [N/mm];Loss angle [deg]\n5;0,1;1e400;2\n"10;0,1;3;4\n' >"$rig/lms_bad.csv"
rm -f /tmp/hem-seed-*
du -sh "$out"
