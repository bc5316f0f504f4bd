#!/bin/sh
# No function of the product's code (app, core, devices, widgets) is over 100 lines (issue 33;
# STYLE.md asks for 60). The tree is clang-formatted (Google style, namespaces not indented), so a
# function defined at namespace scope starts at column 0 and its body ends with a "}" alone at
# column 0; class bodies end with "};" and namespaces with "}  // namespace". Functions defined
# inside a class body are not counted. Usage: function_length_test.sh SOURCE_DIR [LIMIT]
#   LIMIT (default 100): the longest allowed; the longest ten are printed either way.
set -eu
src=$1
limit=${2:-100}
list=$(mktemp)
trap 'rm -f "$list"' EXIT

find "$src/app" "$src/core" "$src/devices" "$src/widgets" -name '*.cpp' -o -name '*.h' | sort |
  while read -r f; do
    awk -v file="${f#"$src"/}" '
      # A signature starts at column 0 (not a comment, a preprocessor line, a namespace or a brace).
      !inside && /^[A-Za-z_~:]/ && !/^(namespace|extern "C"|using |typedef |#)/ {
        if (start == 0) { start = NR; sig = "" }
      }
      !inside && start { sig = sig $0 }
      !inside && start && /\{ *$/ {
        if (sig ~ /\(/ && sig !~ /^(class|struct|enum|union) /) { inside = 1; name = sig }
        else start = 0
        next
      }
      !inside && start && /; *$/ { start = 0 }
      inside && /^\};/ { inside = 0; start = 0 }          # an initializer, not a function
      inside && /^\}$/ {
        sub(/\(.*/, "", name)
        n = split(name, w, " ")
        print NR - start + 1 "\t" file ":" start "\t" w[n]
        inside = 0; start = 0
      }' "$f"
  done | sort -rn >"$list"

total=$(wc -l <"$list")
over=$(awk -v l="$limit" '$1 > l' "$list" | wc -l)
over60=$(awk '$1 > 60' "$list" | wc -l)
echo "functions: $total; over 60 lines: $over60; over $limit: $over. The longest:"
head -10 "$list"
if [ "$total" -lt 500 ]; then
  echo "FAIL: only $total functions found: the scan no longer matches the code's layout"
  exit 1
fi
if [ "$over" -gt 0 ]; then
  echo "FAIL: functions over $limit lines (split them: a helper per step, a struct for options):"
  awk -v l="$limit" '$1 > l' "$list"
  exit 1
fi
echo "ok"
