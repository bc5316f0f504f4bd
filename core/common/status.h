// Errors as values: an expected failure carries a code, a human sentence and where it happened.
// No exception crosses a module boundary; callers test ok() and show message to the operator.
#pragma once

#include <string>
#include <utility>

namespace waymark {

enum class StatusCode {
  kOk,
  kInvalidArgument,  // caller passed something out of range
  kNotFound,         // the thing searched for is not in the input (no finder, no file)
  kCorrupt,          // input is there but malformed (bad checksum, truncated file, bad codeword)
  kUnsupported,      // well formed, but a feature we do not handle
  kTooLarge,         // refused to protect memory or time
  kIoError,          // the operating system said no
};

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message, std::string where = {})
      : code_(code), message_(std::move(message)), where_(std::move(where)) {}
  static Status ok() { return {}; }

  bool isOk() const { return code_ == StatusCode::kOk; }
  explicit operator bool() const { return isOk(); }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  const std::string& where() const { return where_; }
  /// "where: message", or just the message when where is empty.
  std::string text() const { return where_.empty() ? message_ : where_ + ": " + message_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
  std::string where_;
};

}  // namespace waymark
