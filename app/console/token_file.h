// A control token at rest, the agent's and the one a console is given: read from a file only its
// owner can read, or made once and kept in such a file. The token never goes to stdout, stderr or
// the journal.
#pragma once

#include <string>

namespace waymark::console {

/// Reads the token from `path` (one line; surrounding white space is dropped). Refuses a file that
/// its group or others may read or write (unless it is systemd's credential, whose folder the
/// service alone can open), an empty one, and one it cannot open; `why` says which.
bool readTokenFile(const std::string& path, std::string& token, std::string& why);
/// The token kept at `path`: read when the file exists, else made (128 random bits, hex) and
/// written there with mode 0600, its folder made with mode 0700.
bool makeTokenFile(const std::string& path, std::string& token, std::string& why);
/// Where the agent keeps a token it made: $STATE_DIRECTORY/token (the service), else
/// $XDG_STATE_HOME/waymark/agent-token, else ~/.local/state/waymark/agent-token.
std::string defaultTokenPath();

}  // namespace waymark::console
