// A tool's command line as one table: each option's name, value, help and what it does. The
// parser, --help, the man page's OPTIONS section and the README's option list are all made from
// it (`--help-options=roff|markdown` prints the last two; scripts/gen-option-docs writes them
// into the man pages and the README, and the docs_options test checks that they are what the
// tables print), so none of them can name an option the others lack.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace waymark {

/// One entry of a list the docs render: the term ("--listen HOST:PORT", or a command's synopsis)
/// and its help, one paragraph.
struct DocRow {
  std::string term, help;
};

enum class DocFormat { kHelp, kRoff, kMarkdown };
/// The rows as --help prints them (the term, then the help wrapped under it), as a man page's
/// tagged paragraphs (.TP), or as a Markdown list.
std::string renderRows(const std::vector<DocRow>& rows, DocFormat f);
/// "roff" or "markdown" (the values of --help-options); false for anything else.
bool parseDocFormat(const std::string& s, DocFormat& f);
/// The rows every tool's docs end with: --help and --version.
void addHelpAndVersionRows(std::vector<DocRow>& rows);
/// Answers `TOOL --help-options FORMAT`: the rows in that format on `out` and 0, or the refusal
/// on `err` and 2.
int printRows(const std::vector<DocRow>& rows, const std::string& format, const std::string& tool,
              std::ostream& out, std::ostream& err);
/// roff's escapes for running text: backslashes, hyphens (\-), a leading dot or quote.
std::string roffEscape(const std::string& s);

class CliTable {
 public:
  /// `apply` takes the option's value ("" for a flag) and returns why it is refused, or "".
  using Apply = std::function<std::string(const std::string& value)>;
  struct Option {
    std::string name;   // without the leading "--"
    std::string value;  // the value's name ("FILE"); empty: a flag
    std::string help;
    Apply apply;
  };

  /// `tool`: the program's name, for messages; `version`: what --version prints after it;
  /// `usage`: the synopsis and description --help prints before the options.
  CliTable(std::string tool, std::string version, std::string usage);

  CliTable& add(std::string name, std::string value, std::string help, Apply apply);
  CliTable& flag(std::string name, std::string help, std::function<void()> set);

  /// Reads argv[1..] through the table ("--name VALUE" or "--name=VALUE"); --help, --version and
  /// --help-options=roff|markdown are answered here, on `out`. Returns -1 to go on, or the exit
  /// status to stop with: 0 after an answer, 2 after a refusal (said on `err`, with the hint to
  /// --help).
  int parse(int argc, const char* const* argv, std::ostream& out, std::ostream& err) const;

  /// Every option with --help and --version, as the docs list them.
  std::vector<DocRow> rows() const;
  std::string help() const;
  const std::string& tool() const { return tool_; }

 private:
  std::string tool_, version_, usage_;
  std::vector<Option> options_;
};

/// Row readers: the value into `out`, or why not ("takes WHAT, not 'V'"); `what` defaults to
/// the range ("LO to HI").
CliTable::Apply readText(std::string& out);
CliTable::Apply readNumber(double& out, double lo, double hi, std::string what = "");
CliTable::Apply readInt(int& out, int lo, int hi, std::string what = "");
/// A byte count (K, M, G allowed).
CliTable::Apply readBytes(size_t& out, uint64_t lo, uint64_t hi);

/// An option's term as the docs show it: "--name VALUE" (or "--name" for a flag).
std::string optionTerm(const std::string& name, const std::string& value);

}  // namespace waymark
