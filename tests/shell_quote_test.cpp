// Words for a POSIX shell command line (shell_quote.h): what the shell reads back.
#include "shell_quote.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

using namespace rolldem;

namespace {

// What /bin/sh passes to printf as its one argument when given `word`.
std::string through_the_shell(const std::string& word) {
  const std::string command = "printf '%s' " + word;
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return "(popen failed)";
  std::string out;
  char buffer[256];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  ::pclose(pipe);
  return out;
}

}  // namespace

TEST(ShellQuoted, TheShellReadsEveryWordBackUnchanged) {
  for (const std::string& text :
       {std::string(""), std::string("plain"), std::string("two words"), std::string("it's"),
        std::string("''"), std::string("$HOME `date` $(date) \\n \"q\""), std::string("a\nb\tc"),
        std::string("--set rolling=C;rm -rf x"), std::string("*?[]")}) {
    EXPECT_EQ(through_the_shell(shell_quoted(text)), text) << shell_quoted(text);
  }
  EXPECT_EQ(shell_quoted("it's"), "'it'\\''s'");
}
