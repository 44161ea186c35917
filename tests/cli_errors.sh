#!/bin/sh
# cli_errors.sh -- the command line of SPEC section 7 as a user meets it:
# every bad command line exits with status 2 and exactly one line on stderr
# ("dropsheet: error: ..."), nothing on stdout; --help and --version exit 0.
# Run from the repository root:  BUILD=build sh tests/cli_errors.sh
# (DROPSHEET=path overrides the binary, default ./bin/dropsheet).
bin=${DROPSHEET:-./bin/dropsheet}
out=$(mktemp)
errf=$(mktemp)
trap 'rm -f "$out" "$errf"' EXIT
nfail=0

pass() { echo "PASS $1: $2"; }
fail() { echo "FAIL $1: $2"; nfail=$((nfail + 1)); }

if [ ! -x "$bin" ]; then
  fail cli_binary "$bin not found or not executable (run make first)"
  exit 1
fi

# rejects NAME ARGS...: status 2, one stderr line with the prefix, empty stdout.
rejects() {
  name=$1
  shift
  "$bin" "$@" >"$out" 2>"$errf" </dev/null
  rc=$?
  nlines=$(wc -l <"$errf" | tr -d ' ')
  line=$(head -n 1 "$errf")
  case "$line" in "dropsheet: error: "*) prefix=1 ;; *) prefix=0 ;; esac
  if [ "$rc" -eq 2 ] && [ "$nlines" -eq 1 ] && [ "$prefix" -eq 1 ] && [ ! -s "$out" ]; then
    pass "cli_$name" "exit $rc, '$line'"
  else
    fail "cli_$name" "exit $rc (want 2), $nlines stderr lines (want 1): '$line'"
  fi
}

rejects no_arguments
rejects unknown_command walk --protocol clamped
rejects unknown_option run --protocol clamped --thicknes 0.02
rejects missing_value run --protocol clamped --thickness
rejects unknown_sheet_dynamics run --protocol clamped --sheet frozen
rejects coupling_radius_too_small run --protocol clamped --coupling-radius 0.5
rejects coupling_radius_not_a_number run --protocol clamped --coupling-radius wide
rejects coupling_line_out_of_range run --protocol clamped --coupling-line 0.5
rejects coupling_across_out_of_range run --protocol tension --coupling-across 7
rejects unknown_coupling_basis run --protocol clamped --coupling-basis cubic
rejects unknown_contact_transfer run --protocol tension --contact-transfer sharp
rejects ring_needs_tension run --protocol clamped --contact-transfer ring
ringdir=$(mktemp -d)
rejects ring_sheet_without_ring run --protocol tension --sheet-mesh meshes/sheet_g2i.msh --out "$ringdir/run"
rm -rf "$ringdir"
rejects coupling_line_shorter_than_radius run --protocol clamped --coupling-radius 2 --coupling-line 1.5
rejects trailing_garbage run --protocol clamped --thickness 0.02x
rejects unknown_protocol run --protocol bouncy
rejects unknown_lateral run --protocol uniaxial --lateral loose
rejects negative_thickness run --protocol clamped --thickness -1
rejects strain_one run --protocol isotropic --strain 1
rejects theta_low run --protocol clamped --theta-eq 5
rejects tension_zero run --protocol tension --tension 0
rejects unknown_dt_control run --protocol rigid --dt-control sideways
rejects dt_tol_zero run --protocol rigid --dt-tol 0
rejects dt_max_negative run --protocol rigid --dt-max -1
# --model (issue 21): axisym only where the scene is axisymmetric and the
# question an equilibrium it answers; the disc options
rejects unknown_model run --protocol rigid --model 2d
rejects model_axisym_uniaxial run --protocol uniaxial --strain 0.1 --model axisym
rejects model_axisym_square_sheet run --protocol clamped --model axisym
rejects model_axisym_square_isotropic run --protocol isotropic --strain 0.1 --model axisym
rejects model_axisym_mesh_file run --protocol rigid --drop-mesh meshes/drop_coarse.msh --model axisym
rejects model_axisym_sheet_mesh_file run --protocol clamped --sheet-shape disc --sheet-mesh meshes/sheet_g2i.msh --model axisym
rejects model_axisym_dynamics run --protocol rigid --t-end 1 --model axisym
rejects model_axisym_free_drop run --protocol free-drop --model axisym
rejects model_axisym_resume_checkpoints run --protocol rigid --checkpoint-every 5 --model axisym
rejects unknown_sheet_shape run --protocol clamped --sheet-shape hexagon
rejects sheet_radius_without_disc run --protocol clamped --sheet-radius 3
rejects sheet_radius_out_of_range run --protocol clamped --sheet-shape disc --sheet-radius 1
rejects mode_high run --protocol free-drop --mode 11
rejects amplitude_half run --protocol free-drop --amplitude 0.5
rejects dt_negative run --protocol clamped --dt -1
rejects t_end_zero run --protocol clamped --t-end 0
rejects threads_negative run --protocol clamped --threads -2
rejects steps_zero bench --mesh coarse --steps 0
rejects mesh_unknown run --protocol clamped --mesh medium
rejects drop_mesh_missing run --protocol clamped --drop-mesh does/not/exist.msh
rejects missing_protocol run --thickness 0.02

# accepts NAME PATTERN ARGS...: status 0, PATTERN on stdout, nothing on stderr.
accepts() {
  name=$1
  pattern=$2
  shift 2
  "$bin" "$@" >"$out" 2>"$errf" </dev/null
  rc=$?
  if [ "$rc" -eq 0 ] && grep -q -- "$pattern" "$out" && [ ! -s "$errf" ]; then
    pass "cli_$name" "exit 0, $(wc -l <"$out" | tr -d ' ') lines on stdout"
  else
    fail "cli_$name" "exit $rc, stdout has '$pattern': $(grep -c -- "$pattern" "$out"), stderr $(wc -c <"$errf" | tr -d ' ') bytes"
  fi
}

accepts help "usage:" --help
accepts help_lists_options "--strain-rate R" --help
accepts version "^dropsheet 0\.1\.0$" --version

[ "$nfail" -eq 0 ]
