#include "common/cli_table.h"

#include <ostream>
#include <sstream>

#include "common/parse.h"

namespace waymark {

namespace {

constexpr size_t kHelpWidth = 100, kHelpIndent = 6;

/// `text` wrapped at kHelpWidth, each line indented.
std::string wrap(const std::string& text, size_t indent) {
  std::istringstream words(text);
  std::string out, line, w;
  const std::string pad(indent, ' ');
  while (words >> w) {
    if (!line.empty() && pad.size() + line.size() + 1 + w.size() > kHelpWidth) {
      out += pad + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + w;
  }
  if (!line.empty()) out += pad + line + "\n";
  return out;
}

/// A term for roff: its first word bold; an option's value italic, a command's words plain.
std::string roffTerm(const std::string& term) {
  const size_t sp = term.find(' ');
  const std::string head = term.substr(0, sp);
  std::string out = "\\fB" + roffEscape(head) + "\\fR";
  if (sp == std::string::npos) return out;
  const std::string rest = term.substr(sp + 1);
  return out + (term[0] == '-' ? " \\fI" + roffEscape(rest) + "\\fR" : " " + roffEscape(rest));
}

}  // namespace

std::string roffEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\')
      out += "\\e";
    else if (c == '-')
      out += "\\-";
    else
      out += c;
  }
  if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out.insert(0, "\\&");
  return out;
}

namespace {

std::string refusal(const std::string& what, const std::string& v) {
  return "takes " + what + ", not '" + v + "'";
}

template <class T>
std::string range(T lo, T hi) {
  std::ostringstream o;
  o << lo << " to " << hi;
  return o.str();
}

}  // namespace

CliTable::Apply readText(std::string& out) {
  return [&out](const std::string& v) {
    out = v;
    return std::string();
  };
}

CliTable::Apply readNumber(double& out, double lo, double hi, std::string what) {
  if (what.empty()) what = range(lo, hi);
  return [&out, lo, hi, what](const std::string& v) {
    return parseDouble(v, lo, hi, out) ? std::string() : refusal(what, v);
  };
}

CliTable::Apply readInt(int& out, int lo, int hi, std::string what) {
  if (what.empty()) what = range(lo, hi);
  return [&out, lo, hi, what](const std::string& v) {
    return parseInt(v, lo, hi, out) ? std::string() : refusal(what, v);
  };
}

CliTable::Apply readBytes(size_t& out, uint64_t lo, uint64_t hi) {
  const std::string what = "a whole number from " + range(lo, hi) + " (K, M, G allowed)";
  return [&out, lo, hi, what](const std::string& v) {
    uint64_t n = 0;
    if (!parseBytes(v, lo, hi, n)) return refusal(what, v);
    out = static_cast<size_t>(n);
    return std::string();
  };
}

std::string optionTerm(const std::string& name, const std::string& value) {
  return "--" + name + (value.empty() ? "" : " " + value);
}

std::string renderRows(const std::vector<DocRow>& rows, DocFormat f) {
  std::string out;
  for (const DocRow& r : rows) {
    switch (f) {
      case DocFormat::kHelp:
        out += "  " + r.term + "\n" + wrap(r.help, kHelpIndent);
        break;
      case DocFormat::kRoff:
        out += ".TP\n" + roffTerm(r.term) + "\n" + roffEscape(r.help) + "\n";
        break;
      case DocFormat::kMarkdown:
        out += "- `" + r.term + "`: " + r.help + "\n";
        break;
    }
  }
  return out;
}

void addHelpAndVersionRows(std::vector<DocRow>& rows) {
  rows.push_back({"--help", "Print this help and exit."});
  rows.push_back({"--version", "Print the version and exit."});
}

int printRows(const std::vector<DocRow>& rows, const std::string& format, const std::string& tool,
              std::ostream& out, std::ostream& err) {
  DocFormat f;
  if (!parseDocFormat(format, f)) {
    err << tool << ": --help-options takes roff or markdown\n";
    return 2;
  }
  out << renderRows(rows, f);
  return 0;
}

bool parseDocFormat(const std::string& s, DocFormat& f) {
  if (s == "roff")
    f = DocFormat::kRoff;
  else if (s == "markdown")
    f = DocFormat::kMarkdown;
  else
    return false;
  return true;
}

CliTable::CliTable(std::string tool, std::string version, std::string usage)
    : tool_(std::move(tool)), version_(std::move(version)), usage_(std::move(usage)) {}

CliTable& CliTable::add(std::string name, std::string value, std::string help, Apply apply) {
  options_.push_back({std::move(name), std::move(value), std::move(help), std::move(apply)});
  return *this;
}

CliTable& CliTable::flag(std::string name, std::string help, std::function<void()> set) {
  return add(std::move(name), "", std::move(help), [set = std::move(set)](const std::string&) {
    set();
    return std::string();
  });
}

std::vector<DocRow> CliTable::rows() const {
  std::vector<DocRow> r;
  for (const Option& o : options_) r.push_back({optionTerm(o.name, o.value), o.help});
  addHelpAndVersionRows(r);
  return r;
}

std::string CliTable::help() const {
  return usage_ + "\nOptions:\n" + renderRows(rows(), DocFormat::kHelp);
}

int CliTable::parse(int argc, const char* const* argv, std::ostream& out, std::ostream& err) const {
  auto refuse = [&](const std::string& why) {
    err << tool_ << ": " << why << " (" << tool_ << " --help lists the options)\n";
    return 2;
  };
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i], value;
    bool has_value = false;
    if (const size_t eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = a.substr(eq + 1);
      a.resize(eq);
      has_value = true;
    }
    if (a == "--help" || a == "-h") {
      out << help();
      return 0;
    }
    if (a == "--version") {
      out << tool_ << " " << version_ << "\n";
      return 0;
    }
    if (a == "--help-options") {
      if (!has_value && i + 1 < argc) value = argv[++i];
      return printRows(rows(), value, tool_, out, err);
    }
    const Option* o = nullptr;
    if (a.rfind("--", 0) == 0)
      for (const Option& op : options_)
        if (a.compare(2, std::string::npos, op.name) == 0) o = &op;
    if (!o) return refuse("unknown argument " + a);
    if (o->value.empty() && has_value) return refuse(a + " takes no value");
    if (!o->value.empty() && !has_value) {
      if (i + 1 >= argc) return refuse(a + " needs a value (" + o->value + ")");
      value = argv[++i];
    }
    if (const std::string why = o->apply(value); !why.empty()) return refuse(a + ": " + why);
  }
  return -1;
}

}  // namespace waymark
