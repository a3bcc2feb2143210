#pragma once
// An error in a case file or a --set override: names the file, the line and
// the key, so a user can go straight to it. The command line turns it into
// exit status 2 before anything is written.
#include <stdexcept>
#include <string>

namespace latdem::io {

class CaseError : public std::runtime_error {
 public:
  /// `where` is "file:line" or "--set key=value"; `key` the dotted key path.
  CaseError(std::string where, std::string key, const std::string& message)
      : std::runtime_error(format(where, key, message)),
        where_(std::move(where)),
        key_(std::move(key)),
        message_(message) {}

  [[nodiscard]] const std::string& where() const { return where_; }
  [[nodiscard]] const std::string& key() const { return key_; }
  /// What is wrong, without where.
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  static std::string format(const std::string& where, const std::string& key, const std::string& message) {
    std::string text = where.empty() ? std::string() : where + ": ";
    if (!key.empty()) text += key + ": ";
    return text + message;
  }
  std::string where_;
  std::string key_;
  std::string message_;
};

}  // namespace latdem::io
