#!/usr/bin/env bash
# Checks the dependency rules of docs/architecture.md on every #include line
# of the core, the plugins and the command line; prints FILE:LINE: why for
# each violation and exits 1 if there is any (0 when all is well).
#
#   core/     nothing from plugins/ or apps/: no include of a plugin's or the
#             app's file, no relative include that leaves core/.
#   plugins/<family>/<name>/ (and the test plugins tests/plugins/<name>/, the
#             example examples/out_of_tree_plugin/): only granflow/... public
#             headers, files of its own folder, the C++ and C standard
#             libraries (and POSIX system headers), and the declared
#             dependencies: Eigen, yaml-cpp, Boost, and HDF5 where the
#             plugin's CMakeLists.txt links it. Never another plugin's file.
#   apps/<name>/  only granflow/... public headers and its own folder's files
#             (and system headers): nothing from core/src, plugins/ or tests/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

# The C++20 standard library, the C standard library (both spellings) and the
# POSIX headers plugins use.
std_list="algorithm any array atomic barrier bit bitset charconv chrono codecvt compare complex
  concepts condition_variable coroutine deque exception execution filesystem format forward_list
  fstream functional future initializer_list iomanip ios iosfwd iostream istream iterator latch
  limits list locale map memory memory_resource mutex new numbers numeric optional ostream queue
  random ranges ratio regex scoped_allocator semaphore set shared_mutex source_location span
  sstream stack stdexcept stop_token streambuf string string_view syncstream system_error thread
  tuple type_traits typeindex typeinfo unordered_map unordered_set utility valarray variant
  vector version
  cassert cctype cerrno cfenv cfloat cinttypes climits clocale cmath csetjmp csignal cstdarg
  cstddef cstdint cstdio cstdlib cstring ctime cuchar cwchar cwctype
  assert.h ctype.h errno.h fenv.h float.h inttypes.h limits.h locale.h math.h setjmp.h signal.h
  stdarg.h stddef.h stdint.h stdio.h stdlib.h string.h time.h uchar.h wchar.h wctype.h
  unistd.h fcntl.h dlfcn.h dirent.h pthread.h poll.h strings.h"
declare -A std_headers
for h in $std_list; do std_headers[$h]=1; done

# Every source file of the tree's own folders, for "is this include one of ours?".
mapfile -t own_files < <(find core apps plugins tests examples -type f \
  \( -name '*.hpp' -o -name '*.h' -o -name '*.hh' -o -name '*.cpp' -o -name '*.cc' -o -name '*.ipp' -o -name '*.inl' \) | sort)

violations=0
include_re='^[[:space:]]*#[[:space:]]*include[[:space:]]*(["<])([^">]+)[">]'
report() {  # file line message
  echo "$1:$2: $3"
  violations=$((violations + 1))
}

# The files of the tree under one of the given folders whose path ends in /$1.
internal_match() {
  local inc=$1 f prefix
  shift
  for f in "${own_files[@]}"; do
    for prefix in "$@"; do
      if [[ $f == "$prefix"* && ( $f == */"$inc" || $f == "$inc" ) ]]; then
        echo "$f"
        return 0
      fi
    done
  done
  return 1
}

# Path of $1 relative to the root after resolving "..", without needing it to exist.
rel() { realpath -m --relative-to="$root" "$1"; }

# check_file FILE KIND HOME: KIND is core, plugin or app; HOME the folder it
# may include from (core/, the plugin's folder, the app's folder).
check_file() {
  local file=$1 kind=$2 home=$3 dir lineno text inc quote local_path hit
  dir=$(dirname "$file")
  while IFS= read -r line; do
    lineno=${line%%:*}
    text=${line#*:}
    if [[ $text =~ $include_re ]]; then
      quote=${BASH_REMATCH[1]}
      inc=${BASH_REMATCH[2]}
    else
      report "$file" "$lineno" "an #include this check cannot read (computed include?)"
      continue
    fi
    # A quoted include found beside the file: it must stay at home.
    if [[ $quote == '"' && -e $dir/$inc ]]; then
      local_path=$(rel "$dir/$inc")
      if [[ $local_path/ != "$home"* ]]; then
        report "$file" "$lineno" "\"$inc\" is $local_path, outside $home"
      fi
      continue
    fi
    if [[ $inc == ../* || $inc == */../* ]] && [[ $(rel "$dir/$inc")/ != "$home"* ]]; then
      report "$file" "$lineno" "\"$inc\" leaves $home ($(rel "$dir/$inc"))"
      continue
    fi
    if [[ $inc == granflow/* ]]; then
      if [[ -e core/include/$inc ]]; then
        continue
      fi
      report "$file" "$lineno" "$inc is not a public header in core/include/granflow/"
      continue
    fi
    case $kind in
      core)
        if hit=$(internal_match "$inc" plugins/ apps/); then
          report "$file" "$lineno" "core includes $hit"
        fi
        ;;
      app)
        if hit=$(internal_match "$inc" "$home"); then continue; fi
        if hit=$(internal_match "$inc" core/ plugins/ tests/ examples/); then
          report "$file" "$lineno" "the app includes $hit (only granflow/... public headers)"
        fi
        ;;
      plugin)
        if hit=$(internal_match "$inc" "$home"); then continue; fi
        if hit=$(internal_match "$inc" core/ apps/ plugins/ tests/ examples/); then
          report "$file" "$lineno" "a plugin includes $hit (not its own folder's)"
          continue
        fi
        case $inc in
          Eigen/* | unsupported/Eigen/* | yaml-cpp/* | boost/*) continue ;;
          hdf5.h | hdf5_hl.h | H5*.h)
            if grep -q 'hdf5::' "$home/CMakeLists.txt" 2>/dev/null; then continue; fi
            report "$file" "$lineno" "<$inc>: HDF5 is not a declared dependency of $home (its CMakeLists.txt links no hdf5::)"
            continue
            ;;
          sys/*.h) continue ;;
        esac
        if [[ -n ${std_headers[$inc]:-} ]]; then continue; fi
        report "$file" "$lineno" "<$inc> is neither granflow/..., its own folder's, the standard library's nor a declared dependency's (Eigen, yaml-cpp, Boost, HDF5)"
        ;;
    esac
  done < <(grep -nE '^[[:space:]]*#[[:space:]]*include' "$file" || true)
}

for f in "${own_files[@]}"; do
  case $f in
    core/*) check_file "$f" core core/ ;;
    apps/*/*) check_file "$f" app "$(cut -d/ -f1-2 <<<"$f")/" ;;
    plugins/*/*/tests/*) ;;  # a plugin's own tests: test code (GoogleTest, tests/test_support.hpp), as tests/ is
    plugins/*/*/*) check_file "$f" plugin "$(cut -d/ -f1-3 <<<"$f")/" ;;
    tests/plugins/*/*) check_file "$f" plugin "$(cut -d/ -f1-3 <<<"$f")/" ;;
    examples/out_of_tree_plugin/*) check_file "$f" plugin examples/out_of_tree_plugin/ ;;
  esac
done

if ((violations > 0)); then
  echo "check_deps: $violations dependency rule violation(s)" >&2
  exit 1
fi
echo "check_deps: ok (${#own_files[@]} files)"
