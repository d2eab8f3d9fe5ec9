#!/usr/bin/env bash
# Mutation testing of the qanim library with mutmut 3 (not part of CI).
#
#   benchmarks/mutation.sh                  # every module below, one after the other
#   benchmarks/mutation.sh quaternion bvh   # only these modules
#
# Each module runs in its own scratch copy (/tmp/qanim-mutation/<module>, or $MUTATION_WORK)
# with a generated pyproject.toml whose [tool.mutmut] mutates only that module and selects only
# its fast unit tests (never the notebook or browser tests); the repository's own
# pyproject.toml is left alone. Runs under `nice -n 19`, at most $MUTATION_TIMEOUT seconds per
# module (default 900; stopped with SIGINT, so that mutmut saves its verdicts: a SIGTERM in the
# middle of writing mutants/qanim/<module>.py.meta left truncated JSON). Hypothesis runs derandomized (CI=1) and with at most 20 examples per
# property and no shrinking (a profile appended to the scratch copy's conftest.py), so that a rerun gives the same
# verdicts and a mutant costs seconds. A module's scratch directory is kept: a second run resumes
# where a timeout stopped the first (mutmut keeps finished verdicts); MUTATION_FRESH=1 starts over,
# MUTATION_RECHECK=1 runs the survivors again (after new tests were written). A module whose
# source changed since its last run starts over (mutmut would not see which tests reach new code).
# MUTATION_SAMPLE=N checks N mutants per module drawn at random (seeded) from those not yet
# checked, and records them in <scratch>/sample; the summary then estimates the score of ALL
# mutants (exact where checked, the sample's share with its 95 % interval elsewhere). Measured
# on a quiet machine: 2.5–3.6 mutants/s for the numeric modules, ~14/s for the checkers,
# ~0.2/s for ik (its tests run solvers); bvh's 40 took 26 s once its scratch copy existed.
# Writes benchmarks/mutation-summary.md (figures per module, survivors' diffs) from every module
# run so far (results of earlier runs in the scratch directory are kept).
# Needs mutmut 3 in the project's virtual environment: `.venv/bin/pip install -e ".[mutation]"`.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
py="${PYTHON:-$repo/.venv/bin/python}"
[ -x "$py" ] || py="$(command -v python3)"
mutmut="$(dirname "$py")/mutmut"
work="${MUTATION_WORK:-/tmp/qanim-mutation}"
limit="${MUTATION_TIMEOUT:-900}"
sample="${MUTATION_SAMPLE:-0}"

# module (path below qanim/, without .py) -> its fast unit tests
declare -A tests=(
  [_kernels]="tests/test_kernels.py tests/test_quaternion.py tests/test_euler.py"
  [quaternion]="tests/test_quaternion.py tests/test_kernels.py tests/test_euler.py"
  [interpolate]="tests/test_interpolate.py"
  [joints]="tests/test_joints.py"
  [constraints]="tests/test_constraints.py"
  [euler]="tests/test_euler.py tests/test_quaternion.py"
  [skeleton]="tests/test_skeleton.py"
  [bvh]="tests/test_bvh.py"
  [exercises/framework]="tests/test_exercises_framework.py tests/test_checkers.py"
  [channels]="tests/test_channels.py"
  [keyframes]="tests/test_keyframes.py --deselect tests/test_keyframes.py::test_the_command_line_renders_a_bvh_file
              --deselect tests/test_keyframes.py::test_export_writes_gif_and_mp4_with_the_right_frames_and_size
              --deselect tests/test_keyframes.py::test_player_plays_clips_and_motions
              --deselect tests/test_keyframes.py::test_key_editor_adds_moves_and_deletes_keys_and_the_player_follows"
  [ik/*]="tests/test_ik.py"
  [exercises/ch*]="tests/test_checkers.py tests/test_exercises_framework.py"
)
# module -> a pytest -k expression that leaves out mapped tests which cannot see a mutant (a
# subprocess) or which time themselves (under nice 19 and mutmut's tracing they fail anyway)
declare -A skip=(
  [_kernels]="not scene_layer"
  [bvh]="not linear_in_the_number and not huge_frame_count and not a_mangled_file_loads_or_raises_a_bvh_error"
)
order=(_kernels quaternion interpolate joints constraints euler skeleton bvh exercises/framework
       channels keyframes "ik/*" "exercises/ch*")
[ $# -gt 0 ] && order=("$@")

# mutmut run [mutant names] in the module's scratch copy, niced and time-limited
run() {
  (cd "$dir" && env -u PYTHONPATH CI=1 nice -n 19 timeout -s INT -k 60 "$limit" \
     "$mutmut" run --max-children 2 "$@")
}

for module in "${order[@]}"; do
  sel="${tests[$module]:?no tests mapped for $module}"
  dir="$work/${module//\//_}"
  # mutmut collects which tests reach which function once, and afterwards only for NEW tests:
  # after the module's source changed, its new functions would read "no tests". Start over.
  source=$(cat "$repo"/qanim/$module.py | sha256sum | cut -d' ' -f1)
  [ "$(cat "$dir/source.sha256" 2>/dev/null)" = "$source" ] || rm -rf "$dir"
  [ "${MUTATION_FRESH:-0}" = 1 ] && rm -rf "$dir"
  mkdir -p "$dir"
  cp -rp "$repo/qanim" "$repo/tests" "$dir/"
  find "$dir" -name __pycache__ -prune -exec rm -rf {} +
  echo "$source" > "$dir/source.sha256"
  # the hostile-input tests' own @settings(max_examples=...) would override the 20-example profile below
  sed -i -E 's/max_examples=[0-9]+/max_examples=20/' "$dir"/tests/*.py
  printf '%s\n' '' 'from hypothesis import Phase' \
    'settings.register_profile("mutation", settings.get_profile("ci"), max_examples=20,' \
    '                          phases=[Phase.explicit, Phase.reuse, Phase.generate])' \
    'settings.load_profile("mutation")' >> "$dir/tests/conftest.py"
  {
    echo '[tool.mutmut]'
    echo "only_mutate = [\"qanim/$module.py\"]"
    echo 'source_paths = ["qanim"]'
    printf 'pytest_add_cli_args_test_selection = [%s]\n' \
      "$(for t in $sel; do printf '"%s", ' "$t"; done
         [ -n "${skip[$module]:-}" ] && printf '"-k", "%s"' "${skip[$module]}")"
    echo 'pytest_add_cli_args = ["-p", "no:randomly", "-p", "no:cacheprovider", "-q"]'
    echo 'use_git_change_detection = false'
    echo '[tool.pytest.ini_options]'
    echo 'filterwarnings = ["error::RuntimeWarning:qanim.*"]'
    echo 'markers = ["browser: real Chromium"]'
  } > "$dir/pyproject.toml"
  echo "== $module: $sel"
  start=$(date +%s)
  status=0
  if [ "$sample" -gt 0 ]; then
    [ -d "$dir/mutants" ] || run "qanim.${module//\//.}.*__mutmut_1" > "$dir/run.log" 2>&1 || status=$?
    picked=$(cd "$dir" && "$mutmut" results --all true | sed -n 's/^ *\(.*\): not checked$/\1/p' \
             | "$py" -c 'import random, sys; names = sorted(sys.stdin.read().split())
print(" ".join(random.Random(sys.argv[2]).sample(names, min(int(sys.argv[1]), len(names)))))' \
               "$sample" "$module $(cat "$dir/sample" 2>/dev/null | wc -l)")
    printf '%s\n' $picked >> "$dir/sample"
    # shellcheck disable=SC2086  # one argument per mutant
    [ -z "$picked" ] || run $picked >> "$dir/run.log" 2>&1 || status=$?
  else
    run > "$dir/run.log" 2>&1 || status=$?
  fi
  if [ "${MUTATION_RECHECK:-0}" = 1 ]; then
    survivors=$(cd "$dir" && "$mutmut" results | sed -n 's/^ *\(.*\): survived$/\1/p')
    # shellcheck disable=SC2086  # one argument per survivor
    [ -n "$survivors" ] && (run $survivors >> "$dir/run.log" 2>&1) || true
  fi
  echo "$(( $(date +%s) - start )) $status" >> "$dir/seconds"
  echo "   $(( $(date +%s) - start )) s, exit $status"
done

"$py" "$repo/benchmarks/mutation_summary.py" "$work" > "$repo/benchmarks/mutation-summary.md"
echo "wrote benchmarks/mutation-summary.md"
