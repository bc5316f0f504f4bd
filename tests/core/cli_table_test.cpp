// The command-line table (common/cli_table.h): one table read by the parser and printed as
// --help, a man page's list and the README's, so that none of them can lack an option.
#include <gtest/gtest.h>

#include <sstream>

#include "common/cli_table.h"

namespace waymark {
namespace {

struct Args {
  std::string world;
  double speed = 1;
  int fps = 30;
  size_t queue = 0;
  bool quiet = false;
};

CliTable table(Args& a) {
  CliTable t("tool", "1.2", "usage: tool [OPTIONS]\n");
  t.add("world", "FILE", "The world file.", readText(a.world));
  t.add("speed", "X", "Speed against real time.", readNumber(a.speed, 0.01, 100));
  t.add("fps", "N", "Frame rate.", readInt(a.fps, 1, 240));
  t.add("queue-bytes", "N", "Queue budget.", readBytes(a.queue, 1024, 1u << 30));
  t.flag("quiet", "Say less.", [&a] { a.quiet = true; });
  return t;
}

int parse(const CliTable& t, std::vector<const char*> argv, std::string* out = nullptr,
          std::string* err = nullptr) {
  argv.insert(argv.begin(), "tool");
  std::ostringstream o, e;
  const int rc = t.parse(static_cast<int>(argv.size()), argv.data(), o, e);
  if (out) *out = o.str();
  if (err) *err = e.str();
  return rc;
}

TEST(CliTable, ReadsEachRowBothWaysAndGoesOn) {
  Args a;
  const CliTable t = table(a);
  EXPECT_EQ(parse(t, {"--world", "lab.yaml", "--speed=2.5", "--fps", "60", "--queue-bytes", "16M",
                      "--quiet"}),
            -1);
  EXPECT_EQ(a.world, "lab.yaml");
  EXPECT_DOUBLE_EQ(a.speed, 2.5);
  EXPECT_EQ(a.fps, 60);
  EXPECT_EQ(a.queue, 16u << 20);
  EXPECT_TRUE(a.quiet);
}

TEST(CliTable, RefusesWhatItCannotReadWithStatus2AndSaysWhy) {
  Args a;
  const CliTable t = table(a);
  std::string err;
  EXPECT_EQ(parse(t, {"--fps", "0"}, nullptr, &err), 2);
  EXPECT_NE(err.find("--fps: takes 1 to 240, not '0'"), std::string::npos) << err;
  EXPECT_EQ(parse(t, {"--speed", "fast"}, nullptr, &err), 2);
  EXPECT_NE(err.find("--speed"), std::string::npos) << err;
  EXPECT_EQ(parse(t, {"--queue-bytes", "12Q"}, nullptr, &err), 2);
  EXPECT_EQ(parse(t, {"--world"}, nullptr, &err), 2);
  EXPECT_NE(err.find("needs a value (FILE)"), std::string::npos) << err;
  EXPECT_EQ(parse(t, {"--wrold", "x"}, nullptr, &err), 2);
  EXPECT_NE(err.find("unknown argument --wrold"), std::string::npos) << err;
  EXPECT_NE(err.find("tool --help lists the options"), std::string::npos) << err;
  EXPECT_EQ(parse(t, {"--quiet=yes"}, nullptr, &err), 2);
  EXPECT_EQ(parse(t, {"world"}, nullptr, &err), 2);  // not an option at all
  EXPECT_EQ(a.fps, 30);                              // nothing refused was applied
}

TEST(CliTable, HelpVersionAndEachDocListEveryOption) {
  Args a;
  const CliTable t = table(a);
  std::string out;
  EXPECT_EQ(parse(t, {"--version"}, &out), 0);
  EXPECT_EQ(out, "tool 1.2\n");
  EXPECT_EQ(parse(t, {"--help"}, &out), 0);
  const std::string help = out;
  EXPECT_EQ(help.rfind("usage: tool [OPTIONS]\n", 0), 0u);
  std::string roff, md;
  EXPECT_EQ(parse(t, {"--help-options", "roff"}, &roff), 0);
  EXPECT_EQ(parse(t, {"--help-options=markdown"}, &md), 0);
  EXPECT_EQ(parse(t, {"--help-options", "html"}), 2);
  for (const DocRow& r : t.rows()) {
    EXPECT_NE(help.find("  " + r.term + "\n"), std::string::npos) << r.term;
    EXPECT_NE(md.find("- `" + r.term + "`: " + r.help + "\n"), std::string::npos) << r.term;
  }
  EXPECT_EQ(t.rows().size(), 7u);  // the five rows, --help and --version
  EXPECT_NE(roff.find(".TP\n\\fB\\-\\-queue\\-bytes\\fR \\fIN\\fR\nQueue budget.\n"),
            std::string::npos)
      << roff;
  EXPECT_NE(roff.find(".TP\n\\fB\\-\\-quiet\\fR\nSay less.\n"), std::string::npos) << roff;
}

TEST(CliTable, HelpWrapsLongTextUnderItsTerm) {
  const std::string long_help(30, 'x');
  std::string words;
  for (int i = 0; i < 12; ++i) words += long_help + " ";
  const std::string h = renderRows({{"--long VALUE", words}}, DocFormat::kHelp);
  std::istringstream lines(h);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "  --long VALUE");
  int n = 0;
  while (std::getline(lines, line)) {
    ++n;
    EXPECT_LE(line.size(), 100u);
    EXPECT_EQ(line.rfind("      x", 0), 0u) << line;
  }
  EXPECT_GE(n, 4);
}

TEST(CliTable, RoffEscapesWhatRoffWouldRead) {
  EXPECT_EQ(roffEscape("a-b"), "a\\-b");
  EXPECT_EQ(roffEscape("C:\\x"), "C:\\ex");
  EXPECT_EQ(roffEscape(".hidden"), "\\&.hidden");
  EXPECT_EQ(roffEscape("'quoted"), "\\&'quoted");
  // A command's synopsis: its name bold, the rest plain.
  EXPECT_EQ(renderRows({{"info [--verify] FILE", "What."}}, DocFormat::kRoff),
            ".TP\n\\fBinfo\\fR [\\-\\-verify] FILE\nWhat.\n");
}

}  // namespace
}  // namespace waymark
