#include "console/token_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <openssl/rand.h>

namespace waymark::console {

namespace {

bool underCredentials(const std::string& path) {
  const char* creds = std::getenv("CREDENTIALS_DIRECTORY");
  if (!creds || !*creds) return false;
  std::error_code ec;
  const auto dir = std::filesystem::weakly_canonical(creds, ec);
  const auto file = std::filesystem::weakly_canonical(path, ec);
  return !ec && file.parent_path() == dir;
}

std::string trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

}  // namespace

bool readTokenFile(const std::string& path, std::string& token, std::string& why) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    why = "the token file " + path + ": " + std::strerror(errno);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    why = "the token file " + path + " is not a file";
    return false;
  }
  if ((st.st_mode & 077) != 0 && !underCredentials(path)) {
    why = "the token file " + path + " can be read by others (chmod 600 it)";
    return false;
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) {
    why = "cannot read the token file " + path;
    return false;
  }
  token = trimmed(ss.str());
  if (token.empty() || token.find_first_of(" \t\r\n&#?") != std::string::npos) {
    why = "the token file " + path + " holds no token (one word, no '&', '#' or '?')";
    return false;
  }
  return true;
}

bool makeTokenFile(const std::string& path, std::string& token, std::string& why) {
  if (std::filesystem::exists(path)) return readTokenFile(path, token, why);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!dir.empty()) {
    std::filesystem::create_directories(dir, ec);
    if (!ec) std::filesystem::permissions(dir, std::filesystem::perms::owner_all, ec);
  }
  if (ec) {
    why = "cannot make the folder " + dir.string() + " for the token: " + ec.message();
    return false;
  }
  unsigned char b[16];
  if (RAND_bytes(b, sizeof b) != 1) {
    why = "no random bytes for a token";
    return false;
  }
  static const char* hex = "0123456789abcdef";
  token.clear();
  for (unsigned char c : b) {
    token += hex[c >> 4];
    token += hex[c & 15];
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  const std::string line = token + "\n";
  if (fd < 0 || ::write(fd, line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
    why = "cannot write the token file " + path + ": " + std::strerror(errno);
    if (fd >= 0) ::close(fd);
    return false;
  }
  ::close(fd);
  return true;
}

std::string defaultTokenPath() {
  if (const char* s = std::getenv("STATE_DIRECTORY"); s && *s) return std::string(s) + "/token";
  if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x)
    return std::string(x) + "/waymark/agent-token";
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : ".") + "/.local/state/waymark/agent-token";
}

}  // namespace waymark::console
