#!/usr/bin/env bash
# The command line's output safety, bounded input and messages (docs/reliability.md), one
# case per run: cli_output_safety.sh DEPRIT CASE WORKDIR SOURCE_DIR
#
# Fault injection: /dev/full (a device that is always full), ulimit -f (RLIMIT_FSIZE: a
# full disk without a file system of its own; deprit ignores SIGXFSZ so the write fails
# with EFBIG) and strace -e inject (SIGKILL at the Nth write(2), a kill in mid-write).
# Each asserts that the old output is intact or the new one complete, and the exit status.
set -u
deprit=$1
case_name=$2
work=$3
source=$4
theory4=$source/series/order-4/theory.json
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1

fail() {
  echo "FAIL ($case_name): $*" >&2
  exit 1
}

# run EXPECTED_STATUS cmd...: stdout in out.txt, stderr in err.txt.
run() {
  local expected=$1
  shift
  "$@" >out.txt 2>err.txt
  status=$?
  [ "$status" -eq "$expected" ] || fail "$* exited $status, expected $expected; stderr: $(head -c 600 err.txt)"
}

# The error contract: one line "deprit: ...", short, containing the given text.
expect_message() {
  local lines
  lines=$(wc -l <err.txt)
  [ "$lines" -eq 1 ] || fail "expected one line on stderr, got $lines: $(head -c 600 err.txt)"
  grep -q '^deprit: ' err.txt || fail "stderr does not begin with 'deprit: ': $(head -c 600 err.txt)"
  [ "$(wc -c <err.txt)" -le 300 ] || fail "message longer than 300 bytes: $(head -c 600 err.txt)"
  grep -qF -- "$1" err.txt || fail "message lacks '$1': $(cat err.txt)"
}

no_temporaries() {
  local left
  left=$(find "$1" -name '.*.tmp-*' | head -3)
  [ -z "$left" ] || fail "temporaries left behind: $left"
}

same() { cmp -s "$1" "$2" || fail "$1 differs from $2"; }

require_strace() {
  command -v strace >/dev/null || { echo "skipped: strace is not installed"; exit 0; }
}

# A module directory equals another, file for file.
same_module() {
  diff -r "$1" "$2" >/dev/null || fail "the module $1 differs from $2 (a mixture of two modules?)"
}

case $case_name in
# --- 1. Every write checked, every output whole or absent ----------------------------
stdout_full_show)
  "$deprit" show K2_4 --theory "$theory4" >/dev/full 2>err.txt
  [ $? -eq 2 ] || fail "show > /dev/full: exit status is not 2"
  expect_message "cannot write standard output: No space left on device"
  ;;
stdout_full_hamiltonian)
  "$deprit" hamiltonian >/dev/full 2>err.txt
  [ $? -eq 2 ] || fail "hamiltonian > /dev/full: exit status is not 2"
  expect_message "cannot write standard output: No space left on device"
  ;;
stdout_full_mean)
  "$deprit" --quiet mean --case test1 --json >/dev/full 2>err.txt
  [ $? -eq 2 ] || fail "mean --json > /dev/full: exit status is not 2"
  expect_message "cannot write standard output: No space left on device"
  ;;
stdout_full_propagate)
  "$deprit" --quiet propagate --case test1 --periods 0.1 --steps 2000 >/dev/full 2>err.txt
  [ $? -eq 2 ] || fail "propagate > /dev/full: exit status is not 2"
  expect_message "cannot write standard output: No space left on device"
  ;;
propagate_out_full)
  run 2 "$deprit" --quiet propagate --case test1 --periods 0.1 --steps 20 --out /dev/full
  expect_message "cannot write /dev/full: No space left on device"
  [ -c /dev/full ] || fail "/dev/full is no longer a device"
  ;;
propagate_out_fsize)
  run 0 "$deprit" --quiet propagate --case test1 --periods 0.1 --steps 2 --out old.csv
  cp old.csv expected.csv
  (ulimit -f 8; "$deprit" --quiet propagate --case test1 --periods 0.1 --steps 2000 --out old.csv >out.txt 2>err.txt)
  [ $? -eq 2 ] || fail "propagate past ulimit -f: exit status is not 2"
  expect_message "cannot write old.csv: File too large"
  same old.csv expected.csv
  no_temporaries .
  ;;
propagate_out_kill)
  require_strace
  run 0 "$deprit" --quiet propagate --case test1 --periods 0.1 --steps 2 --out old.csv
  cp old.csv expected.csv
  # 2000 rows are three buffers of 64 KiB: killed at the second write.
  strace -o /dev/null -e trace=write -e inject=write:signal=SIGKILL:when=2 \
    "$deprit" --quiet propagate --case test1 --periods 0.1 --steps 2000 --out old.csv >/dev/null 2>&1
  status=$?
  [ $status -ne 0 ] || fail "killed propagate exited 0"
  same old.csv expected.csv
  ;;
generate_fsize)
  run 0 "$deprit" --quiet generate --order 2 --out out
  cp -r out expected
  # Limits of 8 KiB (the first module file fails) and 40 KiB (the module passes, theory.json
  # of order 3, 52 KB, fails).
  for limit in 8 40; do
    (ulimit -f $limit; "$deprit" --quiet generate --order 3 --out out >out.txt 2>err.txt)
    [ $? -eq 2 ] || fail "generate past ulimit -f $limit: exit status is not 2"
    expect_message "File too large"
    same out/theory.json expected/theory.json
    same_module out/cpp expected/cpp
    no_temporaries out
  done
  ;;
generate_kill)
  require_strace
  run 0 "$deprit" --quiet generate --order 3 --out new
  run 0 "$deprit" --quiet generate --order 2 --out out
  cp -r out old
  # The writes of generate --quiet: six module files, then theory.json; a kill at any of
  # them leaves the old theory and module, or (past the last) the new ones, never a mixture.
  for when in 1 3 6 7; do
    strace -o /dev/null -e trace=write -e inject=write:signal=SIGKILL:when=$when \
      "$deprit" --quiet generate --order 3 --out out >/dev/null 2>&1
    [ $? -ne 0 ] || fail "generate killed at write $when exited 0"
    if cmp -s out/theory.json old/theory.json; then
      same_module out/cpp old/cpp
    else
      same out/theory.json new/theory.json
    fi
  done
  # The next run cleans up what the killed ones left.
  run 0 "$deprit" --quiet generate --order 3 --out out
  same out/theory.json new/theory.json
  same_module out/cpp new/cpp
  no_temporaries out
  ;;
generate_cpp_out_foreign)
  mkdir -p mine
  echo keep >mine/notes.txt
  run 2 "$deprit" --quiet generate --order 1 --out out --cpp-out mine
  expect_message "mine holds notes.txt, which is not an emitted file"
  [ -f mine/notes.txt ] || fail "the user's file was deleted"
  [ ! -e out/theory.json ] || fail "theory.json written although the module was refused"
  ;;
latex_fsize)
  run 0 "$deprit" --quiet latex --no-pdf --theory "$theory4" --out doc/theory.tex
  cp doc/theory.tex expected.tex
    (ulimit -f 16; "$deprit" --quiet latex --no-pdf --theory "$theory4" --out doc/theory.tex >out.txt 2>err.txt)
  [ $? -eq 2 ] || fail "latex past ulimit -f: exit status is not 2"
  expect_message "cannot write doc/theory.tex: File too large"
  same doc/theory.tex expected.tex
  no_temporaries doc
  ;;
# --- 2. One writer per output directory ------------------------------------------------
one_writer_generate|one_writer_compare)
  mkdir -p busy
  # Another writer: flock(1) holding the directory's lock (--no-fork: the pid is the holder).
  flock --no-fork busy sleep 30 &
  holder=$!
  for _ in $(seq 100); do flock -n busy true || break; sleep 0.1; done
  if [ "$case_name" = one_writer_generate ]; then
    run 2 "$deprit" --quiet generate --order 1 --out busy
  else
    run 2 "$deprit" --quiet compare --case test1 --order 1 --periods 0.01 --samples 2 --out busy
  fi
  kill $holder
  wait $holder 2>/dev/null
  expect_message "another deprit is writing into busy; wait for it to finish or choose another --out"
  [ -z "$(ls -A busy)" ] || fail "the refused run wrote into busy: $(ls -A busy)"
  run 0 "$deprit" --quiet generate --order 1 --no-cpp --out busy
  ;;
one_writer_bad_arguments)
  # Bad arguments are reported as themselves even while another run holds the directory.
  mkdir -p busy
  flock --no-fork busy sleep 30 &
  holder=$!
  trap 'kill $holder 2>/dev/null' EXIT  # a failure must not leave ctest waiting for the holder
  for _ in $(seq 100); do flock -n busy true || break; sleep 0.1; done
  run 2 "$deprit" --quiet compare --case test1 --orders 5..2 --out busy
  expect_message "--orders expects A..B with 1 <= A <= B <= 30, got '5..2'"
  run 2 "$deprit" --quiet latex --no-pdf --theory "$source/tests/data/not_a_theory.json" --out busy/x.tex
  expect_message "not a deprit attitude theory"
  kill $holder
  wait $holder 2>/dev/null
  ;;
# --- 3. Bounded, checked input ---------------------------------------------------------
theory_dev_zero)
  run 2 timeout 20 "$deprit" show n_mu --theory /dev/zero
  expect_message "cannot read '/dev/zero': it is a device, not a regular file"
  ;;
theory_directory)
  run 2 "$deprit" show n_mu --theory "$work"
  expect_message "it is a directory, not a regular file"
  ;;
theory_too_large)
  truncate -s 1025M sparse.json
  run 2 timeout 20 "$deprit" show n_mu --theory sparse.json
  expect_message "cannot read 'sparse.json': larger than the limit of 1 GiB (raise it with --max-theory-mb)"
  truncate -s 2M small.json
  run 2 "$deprit" show n_mu --theory small.json --max-theory-mb 1
  expect_message "larger than the limit of 1 MiB"
  ;;
times_bad)
  printf '0\n1.5abc\n' >times.txt
  run 2 "$deprit" --quiet propagate --case test1 --times times.txt
  expect_message "times.txt:2: expected a finite time in seconds, got '1.5abc'"
  [ ! -s out.txt ] || fail "CSV written before the error"
  run 2 "$deprit" --quiet propagate --case test1 --times "$work"
  expect_message "it is a directory, not a regular file"
  [ ! -s out.txt ] || fail "CSV written for a directory of times"
  run 2 "$deprit" --quiet propagate --case test1 --times /dev/zero
  expect_message "it is a device, not a regular file"
  printf '0\nnan\n' >nan.txt
  run 2 "$deprit" --quiet propagate --case test1 --times nan.txt
  expect_message "nan.txt:2: expected a finite time"
  printf ' 0 \r\n\n  12.5\t\n' >ok.txt
  run 0 "$deprit" --quiet propagate --case test1 --times ok.txt
  [ "$(wc -l <out.txt)" -eq 3 ] || fail "blank lines and blanks around a time are not ignored"
  ;;
input_checked)
  sed 's/}}$/}, "extra": {"x": 1}}/' "$source/tests/data/propagate_input.json" >extra.json
  grep -q extra extra.json || fail "test set-up: no extra group"
  run 2 "$deprit" --quiet propagate --input extra.json
  expect_message "extra.json: unknown member \"extra\" (only \"state\" and \"params\" are allowed)"
  run 2 "$deprit" --quiet propagate --input /dev/zero
  expect_message "it is a device, not a regular file"
  truncate -s 2M big.json
  run 2 "$deprit" --quiet propagate --input big.json
  expect_message "larger than the limit of 1 MiB"
  ;;
# --- 4. Numbers validated before any output --------------------------------------------
periods_nan)
  run 2 "$deprit" --quiet propagate --case test1 --periods nan --steps 2
  expect_message "--periods must be a positive finite number"
  [ ! -s out.txt ] || fail "output before the error: $(head -c 200 out.txt)"
  run 2 "$deprit" --quiet propagate --case test1 --periods inf --steps 2
  expect_message "--periods must be a positive finite number"
  run 2 "$deprit" --quiet compare --case test1 --periods nan --out cmp
  expect_message "--periods must be a positive finite number"
  run 2 "$deprit" --quiet mean --case test1 --gm nan
  expect_message "--gm must be a positive finite number"
  ;;
periods_overflow)
  run 2 "$deprit" --quiet propagate --case test1 --periods 1e308 --steps 2
  expect_message "gives times beyond the range of double"
  [ ! -s out.txt ] || fail "output before the error: $(head -c 200 out.txt)"
  run 2 "$deprit" --quiet propagate --case test1 --periods 1e999 --steps 2
  expect_message "--periods must be a positive finite number"
  ;;
domain)
  run 2 "$deprit" --quiet propagate --case test1 --gm 1e300 --steps 2
  expect_message "the theory's transformation leaves its domain at this input"
  [ ! -s out.txt ] || fail "output before the error"
  ;;
# --- 5. Names are data -----------------------------------------------------------------
latex_injection)
  sed 's/"symbols": \["M"/"symbols": ["\\\\input{\/etc\/hostname}"/' "$theory4" >evil.json
  grep -qF '\\input{/etc/hostname}' evil.json || fail "test set-up: no injected name"
  run 2 "$deprit" --quiet latex --no-pdf --theory evil.json --out evil.tex
  expect_message "is not an identifier"
  [ ! -e evil.tex ] || fail "a .tex was written from a theory with an injected name"
  sed 's/"symbols": \["M"/"symbols": ["M{"/' "$theory4" >brace.json
  run 2 "$deprit" show K2_2 --theory brace.json --format latex
  expect_message "symbol name \"M{\" is not an identifier"
  # Series names stay free-form; in LaTeX they are escaped.
  sed 's/"series": {/"series": {"\\\\input{\/etc\/hostname}": [["1", [0,0,0,0,0,0,0,0,0,0,0], "cos", [0,0,0]]], /' \
    "$theory4" >series.json
  run 0 "$deprit" show '\input{/etc/hostname}' --theory series.json --format latex
  grep -qF '\input{' out.txt && fail "the series name reached LaTeX as markup: $(cat out.txt)"
  grep -qF '\text{\textbackslash{}input\{/etc/hostname\}}' out.txt || fail "unexpected LaTeX: $(cat out.txt)"
  ;;
# --- 6. Messages stay one short line ---------------------------------------------------
long_numbers)
  digits=$(printf '9%.0s' $(seq 5000))
  run 2 "$deprit" --quiet propagate --state "1,2,3,4,5,$digits" --params 1,2,3,4
  expect_message "is not a finite number"
  run 2 "$deprit" generate --order "$digits" --out x
  expect_message "--order must be an integer from 1 to 30"
  run 2 "$deprit" --quiet mean --case test1 --gm -1
  expect_message "--gm must be a positive finite number"
  sed "0,/\"cos\", \[/s//\"cos\", [$digits, /" "$theory4" >digits.json
  sed -i "0,/\[\"[-0-9\/]*\", \[[-0-9]*,/s//[\"1\", [$digits,/" digits.json
  run 2 "$deprit" show n_mu --theory digits.json
  expect_message "(5000 characters)"
  ;;
unknown_subcommand)
  run 2 "$deprit" frobnicate
  expect_message "unknown subcommand 'frobnicate'"
  run 2 "$deprit" --quiet frobnicate --order 3
  expect_message "unknown subcommand 'frobnicate'"
  ;;
*)
  fail "unknown case"
  ;;
esac
echo "ok: $case_name"
