#!/bin/sh
# The whole tree keeps the committed .clang-format (issue 33): every C++ file under app, core,
# devices, widgets and tests is as clang-format leaves it. Usage: format_check.sh SOURCE_DIR
# To fix: clang-format -i FILE (or, for the tree: git ls-files '*.cpp' '*.h' | xargs clang-format -i)
set -eu
src=$1
command -v clang-format >/dev/null || { echo "FAIL: clang-format is not installed (scripts/packages.txt has it)"; exit 1; }
files=$(cd "$src" && find app core devices widgets tests -name '*.cpp' -o -name '*.h' 2>/dev/null | sort)
n=$(echo "$files" | wc -l)
bad=""
for f in $files; do
  clang-format --style=file "$src/$f" | cmp -s - "$src/$f" || bad="$bad $f"
done
echo "$(clang-format --version | head -1): $n files checked"
if [ -n "$bad" ]; then
  echo "FAIL: not as clang-format leaves them:"
  for f in $bad; do echo "  $f"; done
  exit 1
fi
echo "ok"
