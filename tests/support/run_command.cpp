#include "support/run_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace handshape::testing {
namespace {
std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

CommandResult runCommand(const std::string& command, const std::string& input) {
  namespace fs = std::filesystem;
  char dir_template[] = "/tmp/handshape-cli-XXXXXX";
  const fs::path dir = ::mkdtemp(dir_template);
  { std::ofstream(dir / "in", std::ios::binary) << input; }
  const std::string full = command + " <" + shellQuote((dir / "in").string()) + " >" +
                           shellQuote((dir / "out").string()) + " 2>" +
                           shellQuote((dir / "err").string());
  const int status = std::system(full.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir / "out");
  r.err = slurp(dir / "err");
  fs::remove_all(dir);
  return r;
}

}  // namespace handshape::testing
