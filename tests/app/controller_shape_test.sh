#!/bin/sh
# The console controller's shape (issue 33): a composition root of at most 30 public methods that
# does not branch on the kind of robot (the robot ports answer for themselves), a console library
# that does not see widgets/. (The window's buildUi split by panel: function_length_test.sh.)
# Usage: controller_shape_test.sh SOURCE_DIR
set -eu
src=$1
fail=0
header=$src/app/console/console_controller.h

# Public methods: declarations in the class's public part (comments and nested types' fields
# aside), the constructor, destructor and deleted copies not counted.
public=$(awk '
  /^class ConsoleController \{/ { in_class = 1; next }
  in_class && /^ private:/ { exit }
  in_class {
    sub(/\/\/.*/, "")
    if ($0 ~ /^  [A-Za-z]/ && $0 !~ /^  (using|struct|enum|class) / && $0 ~ /[A-Za-z_][A-Za-z0-9_]*\(/ &&
        $0 !~ /ConsoleController\(|operator=/) n++
  }
  END { print n + 0 }' "$header")
echo "ConsoleController: $public public methods"
if [ "$public" -gt 30 ]; then
  echo "FAIL: more than 30 public methods"
  fail=1
fi

# No branch on the kind of robot in the controller's code.
branches=$(grep -nE 'if \(!?remote_|remote_ \?|refuseInReplay|if \(replaying\(\)|kind\(\) ==' \
  "$src"/app/console/console_controller.cpp "$src"/app/console/controller_*.cpp || true)
if [ -n "$branches" ]; then
  echo "FAIL: the controller branches on the kind of robot:"
  echo "$branches"
  fail=1
fi

# The console library does not see widgets/: not on its include path, and no header of the
# widgets' included by its files.
if awk '/target_include_directories\(waymark_console/,/\)/' "$src/app/CMakeLists.txt" | grep -q widgets; then
  echo "FAIL: waymark_console has widgets/ on its include path"
  fail=1
fi
for h in "$src"/widgets/*.h; do
  name=$(basename "$h")
  if grep -lE "#include \"$name\"" "$src"/app/console/* >/dev/null 2>&1; then
    echo "FAIL: the console includes the widgets' $name"
    fail=1
  fi
done

# (No function over 100 lines, main_window.cpp among them: function_length_test.sh.)

[ "$fail" -eq 0 ] && echo "ok"
exit "$fail"
