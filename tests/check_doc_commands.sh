#!/usr/bin/env bash
# The commands the documents show, as tests/doc_commands.txt lists them: every command shown is
# listed, every listed one is shown, and those marked "run" run as written and succeed.
#   tests/check_doc_commands.sh SOURCE_DIR BUILD_DIR
set -uo pipefail
source_dir=$(realpath "$1")
build_dir=$(realpath "$2")
manifest=$source_dir/tests/doc_commands.txt
docs=("$source_dir/README.md" "$source_dir/cases/README.md" "$source_dir"/docs/*.md)
failures=0
fail() { echo "doc commands: $*" >&2; failures=$((failures + 1)); }

# A command is a code block's line (four spaces in) or an inline code span that starts with a
# program of the project or the tools it documents; a trailing "# comment" is not part of it.
programs='(scripts/|\./build/|cmake |ctest |cpack |mpirun |sph-vis |sph-study |pvpython |apt-get |sudo |LD_LIBRARY_PATH=|ldd )'
shown=$( {
  grep -hE "^    $programs" "${docs[@]}" | sed -E 's/^    //'
  grep -ohE "\`$programs[^\`]*\`" "${docs[@]}" | sed -E 's/^`//; s/`$//'
} | sed -E 's/[[:space:]]+#.*$//; s/[[:space:]]+$//' | sort -u)
listed=$(grep -vE '^(#|$)' "$manifest" | sed -E 's/^[a-z]+[[:space:]]+//; s/[[:space:]]+@[^[:space:]]+$//' | sort -u)
while IFS= read -r command; do
  [ -n "$command" ] || continue
  grep -qxF -- "$command" <<<"$listed" || fail "shown but not in tests/doc_commands.txt: $command"
done <<<"$shown"
# A listed command may be a shown command or one link of a shown chain (a && b).
links=$( { echo "$shown"; sed 's/ && /\n/g' <<<"$shown"; } | sort -u)
while IFS= read -r command; do
  grep -qxF -- "$command" <<<"$links" || fail "listed but shown by no document: $command"
done <<<"$listed"

# A scratch tree: a copy of the sources (a preset configured there builds there), its
# build/release the real build, whose programs the documents run.
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for entry in "$source_dir"/* "$source_dir"/.ci; do
  name=$(basename "$entry")
  [ "$name" = build ] || [ "$name" = output ] || cp -r "$entry" "$scratch/$name"
done
mkdir -p "$scratch/build" "$scratch/output"
ln -s "$build_dir" "$scratch/build/release"
# mpirun as root, and more ranks than this machine's cores (the README says both need flags).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 HWLOC_COMPONENTS=-gl

while IFS= read -r line; do
  kind=${line%% *}
  command=$(sed -E 's/^[a-z]+[[:space:]]+//' <<<"$line")
  case $kind in
    run)
      folder=.
      if [[ $command =~ [[:space:]]+@([^[:space:]]+)$ ]]; then
        folder=${BASH_REMATCH[1]}
        command=${command%"${BASH_REMATCH[0]}"}
      fi
      echo "doc commands: run: $command (in $folder)" >&2
      (cd "$scratch/$folder" && bash -c "$command" >"$scratch/last.log" 2>&1 </dev/null) ||
        fail "failed: $command: $(tail -c 400 "$scratch/last.log")"
      ;;
    syntax)
      first=${command%% *}
      if [[ $first == scripts/* ]]; then
        bash -n "$source_dir/$first" || fail "not a valid script: $first"
      elif [[ $first == ./build/* ]]; then
        rest=${command#"$first"}
        subcommand=$(awk '{ if ($1 !~ /^-/) print $1 }' <<<"$rest")
        (cd "$scratch" && $first $subcommand --help >/dev/null 2>&1) || fail "--help fails: $first $subcommand"
      elif [[ $command =~ ^cmake\ --build\ --preset\ release\ --target\ ([a-z-]+)$ ]]; then
        cmake --build "$build_dir" --target help | grep -qw -- "${BASH_REMATCH[1]}" ||
          fail "no target ${BASH_REMATCH[1]} in the release build"
      else
        fail "no syntax check for: $command"
      fi
      ;;
  esac
done < <(grep -vE '^(#|$)' "$manifest")
# What the runs must have left, as the documents say.
[ -f "$scratch/output/block-drop/frames/frame_000400.png" ] || fail "the block drop left no frame_000400.png"
[ -x "$scratch/DIR/bin/sph-vis" ] || fail "cmake --install left no DIR/bin/sph-vis"
[ "$(tail -n 1 "$scratch/output/dam-break/energy.txt" | cut -d' ' -f1)" = 5 ] || fail "the dam break was not extended to t = 5"
[ "$failures" -eq 0 ] && echo "doc commands: every command shown is listed, and those run succeeded" >&2
exit $((failures > 0))
